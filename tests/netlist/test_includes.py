""".include and .lib: relative paths, library sections, cycles, depth, non-regular files and the sandbox."""

import os
import threading

import pytest

import netc
from netc.netlist.diagnostics import LimitError
from netc.netlist.limits import Limits

MAIN_TAIL = "V1 1 0 1\nR1 1 0 1k\n"


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def errors(path, **kw):
    with pytest.raises(netc.NetlistError) as caught:
        netc.load(path, **kw)
    return caught.value.errors


def test_include_is_relative_to_the_including_file(tmp_path):
    write(tmp_path / "lib" / "parts.inc", ".include more/leaf.inc\nR2 1 2 2k\n")
    write(tmp_path / "lib" / "more" / "leaf.inc", "C1 2 0 1u\n")
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".include lib/parts.inc\n")
    ckt = netc.load(main)
    assert [e.name for e in ckt.elements] == ["V1", "R1", "C1", "R2"]
    assert ckt.element("C1").span.file == str(tmp_path / "lib" / "more" / "leaf.inc")
    assert ckt.element("C1").span.line == 1


def test_inc_abbreviation_and_quoted_paths_with_spaces(tmp_path):
    write(tmp_path / "my parts.cir", "R2 1 0 2k\n")
    write(tmp_path / "other.cir", "R3 1 0 3k\n")
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".inc \"my parts.cir\"\n.INCLUDE 'other.cir'\n")
    assert [e.name for e in netc.load(main).elements][-2:] == ["R2", "R3"]


def test_parsed_text_includes_relative_to_the_working_folder(tmp_path, monkeypatch):
    write(tmp_path / "parts.inc", "R2 1 0 2k\n")
    monkeypatch.chdir(tmp_path)
    assert netc.parse("t\n" + MAIN_TAIL + ".include parts.inc\n").has_element("R2")


def test_lib_takes_only_its_section(tmp_path):
    write(tmp_path / "models.lib", "* library\n.lib fast\nR2 1 0 1\n.endl fast\n.lib slow\nR2 1 0 1meg\n.endl\n")
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".lib models.lib slow\n")
    assert netc.load(main).element("R2").resistance == 1e6


def test_lib_section_may_reference_another_section(tmp_path):
    write(tmp_path / "models.lib", ".lib a\n.lib models.lib b\nR2 1 0 2\n.endl\n.lib b\nR3 1 0 3\n.endl\n")
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".lib models.lib a\n")
    assert [e.name for e in netc.load(main).elements][-2:] == ["R3", "R2"]


def test_missing_lib_section_is_an_error_listing_the_sections(tmp_path):
    write(tmp_path / "models.lib", ".lib fast\nR2 1 0 1\n.endl\n")
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".lib models.lib typical\n")
    [diagnostic] = errors(main)
    assert (diagnostic.span.line, diagnostic.span.column) == (4, 1)
    assert "no section 'typical'" in diagnostic.message and "fast" in diagnostic.message


def test_library_sections_in_an_included_file_are_skipped(tmp_path):
    write(tmp_path / "mixed.inc", "R2 1 0 2\n.lib unused\nR3 1 0 3\n.endl\n")
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".include mixed.inc\n")
    ckt = netc.load(main)
    assert ckt.has_element("R2") and not ckt.has_element("R3")


def test_lib_without_section_or_endl_is_an_error(tmp_path):
    write(tmp_path / "models.lib", "R2 1 0 1\n")
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".lib models.lib\n")
    [diagnostic] = errors(main)
    assert diagnostic.span.line == 4 and "no .endl" in diagnostic.message


def test_include_cycle_is_reported_at_the_card_that_closes_it(tmp_path):
    write(tmp_path / "a.inc", "R2 1 0 1\n.include b.inc\n")
    write(tmp_path / "b.inc", "R3 1 0 1\n  .include a.inc\n")
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".include a.inc\n")
    [diagnostic] = errors(main)
    assert diagnostic.span.file == str(tmp_path / "b.inc")
    assert (diagnostic.span.line, diagnostic.span.column) == (2, 3)
    assert "a.inc -> b.inc -> a.inc" in diagnostic.message


def test_file_including_itself_is_a_cycle(tmp_path):
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".include main.cir\n")
    [diagnostic] = errors(main)
    assert diagnostic.span.line == 4 and "main.cir -> main.cir" in diagnostic.message


def test_include_depth_is_limited(tmp_path):
    for k in range(10):
        write(tmp_path / f"f{k}.inc", f".include f{k + 1}.inc\n")
    write(tmp_path / "f10.inc", "R2 1 0 1\n")
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".include f0.inc\n")
    assert netc.load(main).has_element("R2")
    with pytest.raises(LimitError) as caught:
        netc.load(main, limits=Limits(max_include_depth=5))
    assert "deeper than 5" in caught.value.errors[0].message


def test_missing_include_is_an_error_at_the_card(tmp_path):
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".include nowhere.inc\n")
    [diagnostic] = errors(main)
    assert diagnostic.span.line == 4 and "no such file" in diagnostic.message


def test_including_a_folder_or_a_device_is_refused(tmp_path):
    (tmp_path / "folder").mkdir()
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".include folder\n.include /dev/zero\n")
    found = errors(main)
    assert [d.span.line for d in found] == [4, 5]
    assert "folder" in found[0].message and "not a regular file" in found[1].message


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_fifo_is_refused_without_blocking(tmp_path):
    os.mkfifo(tmp_path / "pipe")
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".include pipe\n")
    result = {}
    thread = threading.Thread(target=lambda: result.update(errors=errors(main)), daemon=True)
    thread.start()
    thread.join(5)
    assert not thread.is_alive(), "reading the FIFO blocked"
    assert "not a regular file" in result["errors"][0].message


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_loading_a_fifo_is_refused(tmp_path):
    os.mkfifo(tmp_path / "pipe.cir")
    with pytest.raises(netc.NetlistError) as caught:
        netc.load(tmp_path / "pipe.cir")
    assert "not a regular file" in str(caught.value)


def test_oversized_file_is_refused(tmp_path):
    write(tmp_path / "big.inc", "* " + "x" * 5000 + "\n")
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".include big.inc\n")
    [diagnostic] = errors(main, limits=Limits(max_file_bytes=1000))
    assert "larger than 1000 bytes" in diagnostic.message


def test_sandbox_refuses_includes_that_resolve_outside_it(tmp_path):
    inside = tmp_path / "box"
    write(tmp_path / "secret.inc", "R2 1 0 1\n")
    write(inside / "ok.inc", "R3 1 0 1\n")
    os.symlink(tmp_path / "secret.inc", inside / "link.inc")
    main = write(
        inside / "main.cir",
        "t\n"
        + MAIN_TAIL
        + f".include ok.inc\n.include ../secret.inc\n.include {tmp_path / 'secret.inc'}\n.include link.inc\n",
    )
    found = errors(main, sandbox=inside)
    assert [d.span.line for d in found] == [5, 6, 7]
    assert all("outside the sandbox" in d.message for d in found)
    escape = write(inside / "escape.cir", "t\n" + MAIN_TAIL + ".include ../secret.inc\n")
    assert netc.load(escape).has_element("R2")  # no sandbox, no refusal


def test_sandbox_allows_everything_inside(tmp_path):
    write(tmp_path / "sub" / "ok.inc", "R3 1 0 1\n")
    main = write(tmp_path / "main.cir", "t\n" + MAIN_TAIL + ".include sub/ok.inc\n")
    assert netc.load(main, sandbox=tmp_path).has_element("R3")


def test_latin1_file_is_read(tmp_path):
    path = tmp_path / "main.cir"
    path.write_bytes(b"t\nV1 1 0 1\nC1 1 0 1\xb5F\n")  # Latin-1 micro sign
    assert netc.load(path).element("C1").capacitance == pytest.approx(1e-6)


def test_missing_netlist_is_a_netlist_error():
    with pytest.raises(netc.NetlistError) as caught:
        netc.load("/nonexistent/netc/main.cir")
    assert "no such file" in str(caught.value)
