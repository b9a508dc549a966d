"""``Circuit.files``: what the front end read, in order, also when it rejects the netlist; `unchanged` checks it.

The digests expected here are SHA-256 of the files' bytes, computed with
hashlib beside the assertion: for a UTF-8 file the text the front end reads
encodes back to those very bytes.
"""

import hashlib
import os

import pytest

import netc
from netc.netlist.circuit import SourceFile
from netc.netlist.frontend import load
from netc.netlist.includes import unchanged

TAIL = "V1 1 0 1\nR1 1 0 1k\n"


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def sha256(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def rejected(path, **options) -> list[SourceFile]:
    """The files ``load`` reports while it rejects ``path``."""
    files: list[SourceFile] = []
    with pytest.raises(netc.NetlistError):
        load(path, files=files, **options)
    return files


def test_the_netlist_comes_first_then_each_included_file_and_library_section_in_the_order_read(tmp_path):
    parts = write(tmp_path / "lib/parts.inc", ".include more/leaf.inc\nR2 1 2 2k\n")
    leaf = write(tmp_path / "lib/more/leaf.inc", "C1 2 0 1u\n")
    models = write(tmp_path / "models.lib", ".lib typ\n.lib models.lib common\nR3 2 0 3k\n.endl\n"
                                            ".lib common\nC2 2 0 2u\n.endl\n.lib slow\nR3 2 0 9k\n.endl\n")  # fmt: skip
    main = write(tmp_path / "main.cir", f"t\n{TAIL}.include lib/parts.inc\n.lib models.lib typ\n")
    circuit = netc.load(main)
    assert circuit.files == (
        SourceFile(str(main), sha256(main)),
        SourceFile(str(parts), sha256(parts)),
        SourceFile(str(leaf), sha256(leaf)),
        SourceFile(str(models), sha256(models), "typ"),
        SourceFile(str(models), sha256(models), "common"),
    )
    assert [e.name for e in circuit.elements] == ["V1", "R1", "C1", "R2", "C2", "R3"]  # what those files hold


def test_a_file_included_twice_is_listed_once(tmp_path):
    part = write(tmp_path / "part.inc", ".param r=1k\n")
    main = write(tmp_path / "main.cir", f"t\n{TAIL}.include part.inc\n.include ./part.inc\n")
    assert netc.load(main).files == (SourceFile(str(main), sha256(main)), SourceFile(str(part), sha256(part)))


def test_text_is_listed_under_its_filename():
    text = f"t\n{TAIL}"
    assert netc.parse(text, filename="<stdin>").files == (
        SourceFile("<stdin>", hashlib.sha256(text.encode()).hexdigest()),
    )


def test_a_rejected_netlist_still_reports_every_file_read_before_the_error(tmp_path):
    broken = write(tmp_path / "broken.inc", "R2 1 2\n")  # a resistor without a value
    main = write(tmp_path / "main.cir", f"t\n{TAIL}.include broken.inc\n")
    assert rejected(main) == [SourceFile(str(main), sha256(main)), SourceFile(str(broken), sha256(broken))]


def test_a_missing_include_is_listed_without_a_digest(tmp_path):
    main = write(tmp_path / "main.cir", f"t\n{TAIL}.include nowhere.inc\n")
    assert rejected(main) == [SourceFile(str(main), sha256(main)), SourceFile(str(tmp_path / "nowhere.inc"), None)]


def test_an_include_the_sandbox_refuses_is_listed_without_a_digest(tmp_path):
    outside = write(tmp_path / "outside.inc", "R2 1 0 2k\n")
    main = write(tmp_path / "lab/main.cir", f"t\n{TAIL}.include ../outside.inc\n")
    files = rejected(main, sandbox=tmp_path / "lab")
    assert files == [SourceFile(str(main), sha256(main)), SourceFile(str(outside), None)]


def test_a_missing_netlist_is_listed_without_a_digest(tmp_path):
    assert rejected(tmp_path / "nowhere.cir") == [SourceFile(str(tmp_path / "nowhere.cir"), None)]


def test_unchanged_follows_the_content_of_every_file_read(tmp_path):
    models = write(tmp_path / "models.lib", ".lib typ\nR2 1 0 2k\n.endl\n.lib slow\nR2 1 0 9k\n.endl\n")
    main = write(tmp_path / "main.cir", f"t\n{TAIL}.lib models.lib typ\n.include later.inc\n.include latin.inc\n")
    (tmp_path / "latin.inc").write_bytes("* résistance\n".encode("latin-1"))  # not UTF-8: read as Latin-1
    files = rejected(main)  # later.inc does not exist yet
    assert unchanged(files)
    os.utime(models, (0, 0))  # touched, not changed
    assert unchanged(files)
    models.write_text(models.read_text().replace("9k", "8k"))  # even a section this netlist does not take
    assert not unchanged(files)
    models.write_text(models.read_text().replace("8k", "9k"))
    assert unchanged(files)
    write(tmp_path / "later.inc", "R3 1 0 3k\n")  # the missing file appears
    assert not unchanged(files)


def test_unchanged_sees_a_link_repointed_and_the_sandbox_as_the_front_end_does(tmp_path):
    write(tmp_path / "lab/v1.inc", "R2 1 0 2k\n")
    write(tmp_path / "lab/v2.inc", "R2 1 0 5k\n")
    (tmp_path / "lab/part.inc").symlink_to(tmp_path / "lab/v1.inc")
    write(tmp_path / "outside.inc", "R3 1 0 3k\n")
    main = write(tmp_path / "lab/main.cir", f"t\n{TAIL}.include part.inc\n.include ../outside.inc\n")
    lab = tmp_path / "lab"
    files = rejected(main, sandbox=lab)  # outside.inc is refused
    assert unchanged(files, sandbox=lab)
    assert not unchanged(files)  # without the sandbox outside.inc reads, so the answer would differ
    (tmp_path / "lab/part.inc").unlink()
    (tmp_path / "lab/part.inc").symlink_to(tmp_path / "lab/v2.inc")
    assert not unchanged(files, sandbox=lab)
