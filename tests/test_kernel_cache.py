"""The compiled-kernel cache loads only this user's intact libraries (issue 18).

Each case runs a fresh Python process (a crash — SIGBUS from a truncated library — would
end it with a signal, not an exception) against a cache planted with a damaged or foreign
library. A foreign library carries a constructor that writes a marker file when loaded:
the marker must never appear.
"""
import math
import os
import stat
import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.slow                 # fresh processes compiling kernels: ~20 s in all

CODE = ("from aerotraj.models import ARROW_7_3_4; from aerotraj.simulate import BatchEngine; "
        "print(BatchEngine(ARROW_7_3_4.model().with_independent('x_f'), 10).run("
        "{'u': 210.0, 'w': 0.0, 'q': 0.0, 't': 0.0, 'z_f': 0.0, 'theta': 0.1}, span=300.0)['h'][0])")


def run(cache, tmp_path):
    env = {**os.environ, "AEROTRAJ_CACHE": str(cache), "TMPDIR": str(tmp_path)}
    return subprocess.run([sys.executable, "-c", CODE], env=env, capture_output=True, text=True, timeout=300)


def libraries(cache):
    return sorted((cache / "kernels").glob("*.so"))


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """A first build into a fresh cache: its height, and the library and index it wrote."""
    tmp = tmp_path_factory.mktemp("first")
    done = run(tmp / "cache", tmp)
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""
    return float(done.stdout), tmp / "cache"


def planted_library(tmp_path, marker):
    """A valid shared library whose constructor writes ``marker`` (someone else's code)."""
    src = tmp_path / "evil.c"
    src.write_text(textwrap.dedent(f"""
        #include <stdio.h>
        __attribute__((constructor)) static void planted(void) {{
            FILE *f = fopen("{marker}", "w"); if (f) {{ fputs("ran", f); fclose(f); }}
        }}
    """))
    out = tmp_path / "evil.so"
    subprocess.run(["gcc", "-shared", "-fPIC", str(src), "-o", str(out)], check=True)
    return out.read_bytes()


def copy_cache(reference, tmp_path):
    import shutil
    cache = tmp_path / "cache"
    shutil.copytree(reference[1], cache)
    return cache


def test_a_new_cache_is_private(reference):
    kernels = reference[1] / "kernels"
    assert stat.S_IMODE(kernels.stat().st_mode) == 0o700
    assert len(libraries(reference[1])) == 1 and len(list(kernels.glob("*.sha256"))) == 1


@pytest.mark.parametrize("damage", ["truncated", "empty"])
def test_a_damaged_library_is_rebuilt_with_one_notice(reference, tmp_path, damage):
    cache = copy_cache(reference, tmp_path)
    lib, = libraries(cache)
    data = lib.read_bytes()
    lib.write_bytes(data[: len(data) // 2] if damage == "truncated" else b"")
    done = run(cache, tmp_path)
    assert done.returncode == 0, done.stderr                 # no SIGBUS (returncode -7), no error
    assert float(done.stdout) == reference[0]                # the same bits as the first build
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "rebuilding" in lines[0] and str(lib) in lines[0]
    assert lib.read_bytes() == data                          # rebuilt whole
    assert run(cache, tmp_path).stderr == ""                 # and trusted again, silently


def test_a_foreign_library_under_the_kernels_name_is_never_loaded(reference, tmp_path):
    cache = copy_cache(reference, tmp_path)
    lib, = libraries(cache)
    marker = tmp_path / "planted-code-ran"
    lib.write_bytes(planted_library(tmp_path, marker))
    done = run(cache, tmp_path)
    assert done.returncode == 0, done.stderr
    assert not marker.exists()
    assert float(done.stdout) == reference[0] and "rebuilding" in done.stderr


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0, reason="planting another owner needs root")
def test_a_cache_owned_by_another_user_is_not_used(reference, tmp_path):
    cache = copy_cache(reference, tmp_path)
    marker = tmp_path / "planted-code-ran"
    lib, = libraries(cache)
    lib.write_bytes(planted_library(tmp_path, marker))
    index, = (cache / "kernels").glob("*.sha256")
    import hashlib
    index.write_text(hashlib.sha256(lib.read_bytes()).hexdigest())    # a consistent plant
    os.chown(cache / "kernels", 12345, 12345)
    done = run(cache, tmp_path)
    assert done.returncode == 0, done.stderr
    assert not marker.exists() and float(done.stdout) == reference[0]
    assert "another user" in done.stderr and len(done.stderr.strip().splitlines()) == 1


def test_a_symlinked_cache_is_not_used_and_the_fallback_is_private(reference, tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (tmp_path / "cache").mkdir()
    (tmp_path / "cache" / "kernels").symlink_to(elsewhere)
    done = run(tmp_path / "cache", tmp_path)
    assert done.returncode == 0 and math.isfinite(float(done.stdout))
    assert "symlink" in done.stderr and not list(elsewhere.iterdir())
    assert not list(tmp_path.glob("aerotraj-kernels-*"))    # the private fallback is removed at exit


def test_a_loose_mode_on_the_users_own_cache_is_tightened(reference, tmp_path):
    cache = copy_cache(reference, tmp_path)
    os.chmod(cache / "kernels", 0o777)
    done = run(cache, tmp_path)
    assert done.returncode == 0 and float(done.stdout) == reference[0]
    assert stat.S_IMODE((cache / "kernels").stat().st_mode) == 0o700
