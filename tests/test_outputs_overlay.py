"""The recording's overlay: injected into the page before its body ends,
its text escaped."""

import re

import pytest

from incapability.diagrams.outputs.overlay import (
    Caption,
    InjectOverlay,
    Overlay,
    Track,
)


def test_overlay_is_injected_before_the_body_ends_and_escaped():
    page = "<html><body><p>scene</p></body></html>"
    overlay = Overlay(
        title="lift & carry",
        tracks=[Track(captions=[Caption(1.0, 2.0, "a </script> b")])],
    )
    dut = InjectOverlay(page, overlay)
    assert dut.startswith("<html><body><p>scene</p>")
    assert dut.endswith("</body></html>")
    assert "<b>lift &amp; carry</b>" in dut
    assert 'id="incapability-caption-0"' in dut
    # The caption's text is data, and cannot end the script early.
    assert "a <\\/script> b" in dut and "a </script> b" not in dut
    # Nothing is loaded from the network.
    assert not re.search(r"<script[^>]+src=|https?://", dut)
    with pytest.raises(ValueError, match="</body>"):
        InjectOverlay("<html></html>", overlay)
