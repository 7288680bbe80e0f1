"""An NLP assembled from small repeated blocks, with derivatives taken block by block.

A collocation NLP is the same small function (one mesh interval) repeated ``N`` times
on overlapping slices of the variable vector, plus a few boundary terms. Letting
CasADi differentiate the assembled expression costs the number of Jacobian colours
times the size of the whole graph; here each block is differentiated once (exact
sparse Jacobian, gradient and Lagrangian Hessian of the small function, by SX
algorithmic differentiation), evaluated on all its instances with ``Function.map``,
and the nonzeros are scattered into the global sparse matrices (entries shared by
several instances, such as those of a static decision variable, are summed). The
result is handed to ``nlpsol`` as its ``grad_f``, ``jac_g`` and ``hess_lag``
functions, so building the NLP costs a few small AD passes instead of one large one.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

__all__ = ["Block", "assemble_nlp", "block_terms"]


@dataclass(frozen=True)
class Block:
    """Constraint rows and an objective term produced by one function on many slices.

    Attributes
    ----------
    fn : casadi.Function
        ``fn(v, p, c) -> (g, f)``: local variables ``v`` (column), the NLP parameters
        ``p`` and per-instance constants ``c`` to constraint rows ``g`` (column) and an
        objective term ``f`` (scalar).
    index : ndarray of int, shape (nv, n)
        Global variable index of every local variable, one column per instance.
    consts : ndarray, shape (nc, n)
        Constants of every instance.
    linear : ndarray, shape (ng, nv), optional
        A constant matrix ``A``: the rows are ``g = fn(v, p, c) + A v``. Keeping the
        linear part (collocation differentiation, continuity) out of ``fn`` leaves
        AD only the pointwise nonlinear part, whose derivatives are block-diagonal and
        cheap to colour.
    """

    fn: ca.Function
    index: np.ndarray
    consts: np.ndarray
    linear: np.ndarray | None = None

    @property
    def instances(self) -> int:
        """Number of instances."""
        return self.index.shape[1]

    @property
    def rows(self) -> int:
        """Constraint rows of one instance."""
        return self.fn.size1_out(0)


def _scatter(rows: np.ndarray, cols: np.ndarray, values: ca.MX, shape) -> ca.MX:
    """Sparse matrix with ``values[k]`` added at ``(rows[k], cols[k])`` (duplicates summed)."""
    if not rows.size:
        return ca.MX(*shape)
    linear = cols.astype(np.int64) * shape[0] + rows.astype(np.int64)      # column-major (CCS) order
    unique, inverse = np.unique(linear, return_inverse=True)
    pattern = ca.Sparsity.triplet(shape[0], shape[1], (unique % shape[0]).tolist(),
                                  (unique // shape[0]).tolist())
    if unique.size == linear.size:                  # no duplicates: a permutation, not a summing matrix
        return ca.MX(pattern, values[np.argsort(inverse).tolist()])
    summing = ca.DM(ca.Sparsity.triplet(unique.size, linear.size, inverse.tolist(), list(range(linear.size))),
                    1.0)                                          # sorts the entries and sums duplicates
    return ca.MX(pattern, ca.mtimes(summing, values))


def _nonzeros(matrix: ca.SX) -> ca.SX:
    """The structural nonzeros of a sparse SX matrix as a dense column."""
    return ca.densify(matrix.nz[:]) if matrix.nnz() else ca.SX(0, 1)


def gathered(block: Block, w: ca.MX) -> ca.MX:
    """The block's variables, one column per instance, taken from the NLP variables ``w``.

    Parameters
    ----------
    block : Block
        The block.
    w : casadi.MX
        The NLP variables.
    """
    nv, n = block.index.shape
    return ca.reshape(w[block.index.ravel(order="F").tolist()], nv, n)


def block_terms(block: Block, w: ca.MX, p: ca.MX, V: ca.MX | None = None) -> tuple[ca.MX, ca.MX]:
    """The rows ``G`` (one column per instance, linear part included) and objective terms ``F`` of a block.

    Parameters
    ----------
    block : Block
        The block.
    w, p : casadi.MX
        The NLP variables and parameters.
    V : casadi.MX, optional
        ``gathered(block, w)`` when the caller has it already (one gather, not two).
    """
    n = block.index.shape[1]
    V = gathered(block, w) if V is None else V
    G, F = block.fn.map(n)(V, p, ca.DM(block.consts))
    if block.linear is not None:
        G = G + ca.mtimes(ca.DM(ca.sparsify(ca.DM(block.linear))), V)
    return G, F


def assemble_nlp(blocks: list[Block], n_w: int, n_p: int) -> tuple[dict, dict]:
    """The NLP of the blocks and its derivative functions for ``nlpsol``.

    Parameters
    ----------
    blocks : list of Block
        Their rows are stacked in order (instance by instance); their objective terms add.
    n_w, n_p : int
        Number of NLP variables and parameters.

    Returns
    -------
    nlp : dict
        ``{"x", "p", "f", "g"}`` MX expressions (a few nodes: the mapped block functions).
    derivatives : dict
        ``{"grad_f", "jac_g", "hess_lag"}`` Functions (Hessian upper triangle).
    """
    w, p = ca.MX.sym("w", n_w), ca.MX.sym("p", n_p)
    sigma = ca.MX.sym("sigma")
    n_g = sum(b.rows * b.instances for b in blocks)
    lam = ca.MX.sym("lam_g", n_g)
    g_parts, f = [], ca.MX(0)
    jac = ([], [], [])
    grad = ([], [])
    hess = ([], [], [])
    offset = 0
    for b in blocks:
        nv, n, ng = b.index.shape[0], b.instances, b.rows
        v, pl, c = ca.SX.sym("v", nv), ca.SX.sym("p", n_p), ca.SX.sym("c", b.consts.shape[0])
        gl, fl = b.fn(v, pl, c)
        J, dfdv = ca.jacobian(gl, v), ca.densify(ca.gradient(fl, v))
        sig, lam_l = ca.SX.sym("sigma"), ca.SX.sym("lam", ng)
        H = ca.hessian(sig * fl + ca.dot(lam_l, gl), v)[0]
        V = gathered(b, w)
        C = ca.DM(b.consts)
        G, F = block_terms(b, w, p, V)
        g_parts.append(ca.vec(G))
        f += ca.sum2(F)
        inst = np.arange(n)
        row_base = offset + inst * ng                                           # (n,)
        if J.nnz():
            Jn = ca.Function("jac_block", [v, pl, c], [_nonzeros(J)]).map(n)(V, p, C)
            jr, jc = np.array(J.sparsity().get_triplet())
            jac[0].append((row_base[None, :] + jr[:, None]).ravel(order="F"))
            jac[1].append(b.index[jc, :].ravel(order="F"))
            jac[2].append(ca.vec(Jn))
        if b.linear is not None:
            lr, lc = np.nonzero(b.linear.T)                                  # column-major order
            lr, lc = lc, lr
            jac[0].append((row_base[None, :] + lr[:, None]).ravel(order="F"))
            jac[1].append(b.index[lc, :].ravel(order="F"))
            jac[2].append(ca.repmat(ca.MX(ca.DM(b.linear[lr, lc])), n, 1))      # not n stored copies
        if ca.depends_on(fl, v):
            Gn = ca.Function("grad_block", [v, pl, c], [dfdv]).map(n)(V, p, C)
            grad[0].append(b.index.ravel(order="F"))
            grad[1].append(ca.vec(Gn))
        if H.nnz():
            Hn = ca.Function("hess_block", [v, pl, c, sig, lam_l], [_nonzeros(H)]).map(n)(
                V, p, C, sigma, ca.reshape(lam[offset:offset + ng * n], ng, n))
            hr, hc = np.array(H.sparsity().get_triplet())
            I, K = b.index[hr, :].ravel(order="F"), b.index[hc, :].ravel(order="F")
            keep = np.flatnonzero(I <= K)
            hess[0].append(I[keep])
            hess[1].append(K[keep])
            hess[2].append(ca.vec(Hn)[keep.tolist()])
        offset += ng * n
    g = ca.vertcat(*g_parts)

    def cat(parts, dtype=np.int64):
        return np.concatenate(parts).astype(dtype) if parts else np.zeros(0, dtype)

    J = _scatter(cat(jac[0]), cat(jac[1]), ca.vertcat(*jac[2]), (n_g, n_w))
    grad_f = ca.densify(_scatter(cat(grad[0]), np.zeros(cat(grad[0]).size, np.int64), ca.vertcat(*grad[1]),
                                 (n_w, 1)))
    H = _scatter(cat(hess[0]), cat(hess[1]), ca.vertcat(*hess[2]), (n_w, n_w))
    derivatives = {
        "grad_f": ca.Function("nlp_grad_f", [w, p], [f, grad_f], ["x", "p"], ["f", "grad_f_x"]),
        "jac_g": ca.Function("nlp_jac_g", [w, p], [g, J], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [w, p, sigma, lam], [H], ["x", "p", "lam_f", "lam_g"],
                                ["hess_gamma_x_x"]),
    }
    return {"x": w, "p": p, "f": f, "g": g}, derivatives
