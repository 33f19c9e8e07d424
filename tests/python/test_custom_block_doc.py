"""Every code excerpt of docs/custom-blocks.md is cut verbatim from examples/custom_block/, and its
shell commands are fit to run as written (.ci/consumer-test.sh runs them: a full install and
build, too slow here; these tests check its runner, doc_commands.py, and what the commands name)."""
import re

import doc_commands
from conftest import ROOT


def test_tutorial_excerpts_are_the_example_code():
    doc = (ROOT / "docs" / "custom-blocks.md").read_text()
    excerpts = re.findall(r"<!-- from: (\S+)#(\S+) -->\n```\w+\n(.*?)\n```", doc, re.S)
    assert len(excerpts) >= 5
    for fname, tag, code in excerpts:
        text = (ROOT / "examples" / "custom_block" / fname).read_text()
        m = re.search(r"(?:#|//) \[" + tag + r"\]\n(.*?)\n[ ]*(?:#|//) \[" + tag + r"\]", text, re.S)
        assert m, f"{fname} has no region {tag}"
        assert m.group(1) == code, f"docs/custom-blocks.md excerpt {fname}#{tag} is stale"


def test_doc_commands_change_only_the_two_paths():
    doc = (ROOT / "docs" / "custom-blocks.md").read_text()
    run = doc_commands.script(doc, "/s r c", "/p")
    written = "\n".join(doc_commands.marked_blocks(doc, "commands")).splitlines()
    changed = [(a, b) for a, b in zip(written, run.splitlines()) if a != b]
    assert len(run.splitlines()) == len(written)
    assert [b for _, b in changed] == ["export BLOCKSIM_SRC='/s r c'", "export PREFIX=/p"]
    assert len(written) >= 12  # install, copy, build, run, the plugin's diagrams


def test_doc_commands_refer_to_files_of_the_example():
    doc = (ROOT / "docs" / "custom-blocks.md").read_text()
    run = "\n".join(doc_commands.marked_blocks(doc, "commands"))
    example = ROOT / "examples" / "custom_block"
    assert 'cp -r "$BLOCKSIM_SRC/examples/custom_block" my_blocks' in run
    for diagram in re.findall(r"blocksim run (?:--allow-plugins )?(\S+\.json)", run):
        assert (example / diagram).is_file(), diagram
    # The plugin the commands and the diagrams load is the library CMakeLists.txt builds.
    target = re.search(r"blocksim_add_plugin\((\w+)", (example / "CMakeLists.txt").read_text())[1]
    assert f"--plugin ./build/lib{target}.so" in run
    for diagram in ("diagram.json", "stick_slip.json"):
        assert f'"plugins": ["build/lib{target}.so"]' in (example / diagram).read_text()


def test_doc_output_is_compared_numbers_aside():
    doc = "<!-- test: output -->\n```text\nt = [0, 8], 57 steps, 2 events, wrote a.json\n```\n"
    assert doc_commands.missing_output(doc, "x\nt = [0, 8], 61 steps, 2e0 events, wrote a.json\n") == []
    assert doc_commands.missing_output(doc, "t = [0, 8], 57 steps, 2 events, wrote b.json\n") == [
        "t = [0, 8], 57 steps, 2 events, wrote a.json"]
