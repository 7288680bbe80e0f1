"""Writing a figure: the one place a figure becomes a file."""

from __future__ import annotations

from pathlib import Path

from ..files import atomic_path

__all__ = ["save_figure", "show_or_save"]


def save_figure(figure, path, *, dpi: int = 130):
    """Write ``figure`` to ``path`` atomically (format from the suffix) and close it.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    path : str or path-like
        File to write, e.g. ``out/arrow.png``; its directory must exist.
    dpi : int
        Resolution of raster formats.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    import matplotlib.pyplot as plt

    with atomic_path(path) as tmp:
        figure.savefig(tmp, dpi=dpi, format=Path(path).suffix.lstrip(".") or "png")
    plt.close(figure)
    return Path(path)


def show_or_save(figure, out, name: str):
    """Show ``figure`` (``out`` None) or write it as ``out/name`` and say so: the end of a worked example.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    out : path-like or None
        Directory to write into (created if missing); None shows the figure with
        ``pyplot.show`` (which the documentation gallery captures).
    name : str
        File name, e.g. ``"glide.png"``.

    Returns
    -------
    pathlib.Path or None
        The file written, if any.
    """
    import matplotlib.pyplot as plt

    if out is None:
        plt.show()
        return None
    directory = Path(out)
    directory.mkdir(parents=True, exist_ok=True)
    path = save_figure(figure, directory / name)
    print(f"wrote {path}")
    return path
