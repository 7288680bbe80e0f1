"""A user's files in an ``--out`` directory (issue 18): only this program's own, unchanged files go.

The stale-file cleanup removes a file only if the previous ``result.json`` was written by
aerotraj (its ``"producer"`` marker), names it as a plain file name, and records a SHA-256
that the file on disk still has. Expected outcomes are the user's bytes, compared directly.
"""
import hashlib
import json

import aerotraj
from aerotraj.apps._output import PRODUCER


def sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def previous(directory, files, sha256=None, producer=True):
    record = {"files": [*files, "result.json"], "sha256": sha256 or {}}
    if producer:
        record["producer"] = PRODUCER
    (directory / "result.json").write_text(json.dumps(record))


def test_the_producer_marker_names_this_program_and_version():
    assert PRODUCER == f"aerotraj {aerotraj.__version__}"


def test_another_programs_result_json_is_never_trusted(tmp_path, console):
    (tmp_path / "data.csv").write_bytes(b"1,2,3\n")
    (tmp_path / "notes.txt").write_bytes(b"mine")
    digests = {"data.csv": sha(b"1,2,3\n"), "notes.txt": sha(b"mine")}
    previous(tmp_path, ["data.csv", "notes.txt"], digests, producer=False)
    status, _, err = console(["trim", "navion", "--out", tmp_path, "--quiet"])
    assert status == 0, err
    assert (tmp_path / "data.csv").read_bytes() == b"1,2,3\n" and (tmp_path / "notes.txt").read_bytes() == b"mine"
    record = json.loads((tmp_path / "result.json").read_text())
    assert record["producer"] == PRODUCER


def test_a_file_changed_since_aerotraj_wrote_it_stays(tmp_path, console):
    (tmp_path / "trim_sweep.png").write_bytes(b"edited by the user")
    previous(tmp_path, ["trim_sweep.png"], {"trim_sweep.png": sha(b"the bytes aerotraj wrote")})
    assert console(["trim", "navion", "--out", tmp_path, "--quiet"])[0] == 0
    assert (tmp_path / "trim_sweep.png").read_bytes() == b"edited by the user"


def test_a_file_without_a_recorded_hash_stays(tmp_path, console):
    (tmp_path / "old.png").write_bytes(b"x")
    previous(tmp_path, ["old.png"], {})
    assert console(["trim", "navion", "--out", tmp_path, "--quiet"])[0] == 0
    assert (tmp_path / "old.png").exists()


def test_names_reaching_outside_the_directory_are_ignored(tmp_path, console):
    out = tmp_path / "out"
    out.mkdir()
    (tmp_path / "x").write_bytes(b"outside")
    previous(out, ["../x", str(tmp_path / "x")], {"../x": sha(b"outside"), str(tmp_path / "x"): sha(b"outside")})
    assert console(["trim", "navion", "--out", out, "--quiet"])[0] == 0
    assert (tmp_path / "x").read_bytes() == b"outside"


def test_a_symlink_named_by_the_previous_run_is_not_followed(tmp_path, console):
    out = tmp_path / "out"
    out.mkdir()
    (tmp_path / "precious").write_bytes(b"p")
    (out / "plot.png").symlink_to(tmp_path / "precious")
    previous(out, ["plot.png"], {"plot.png": sha(b"p")})
    assert console(["trim", "navion", "--out", out, "--quiet"])[0] == 0
    assert (tmp_path / "precious").read_bytes() == b"p" and (out / "plot.png").is_symlink()


def test_this_programs_own_unchanged_files_are_removed(tmp_path, console):
    assert console(["trim", "navion", "--speeds", "100", "200", "--points", "3", "--out", tmp_path, "--quiet"])[0] == 0
    assert (tmp_path / "trim_sweep.png").exists()
    assert console(["trim", "navion", "--out", tmp_path, "--quiet"])[0] == 0
    assert not (tmp_path / "trim_sweep.png").exists()
