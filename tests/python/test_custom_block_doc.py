"""Every code excerpt of docs/custom-blocks.md is cut verbatim from examples/custom_block/."""
import re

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
