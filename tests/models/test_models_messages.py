"""Model constructors given a value they do not accept list the accepted ones."""

from __future__ import annotations

import re

import pytest

from robotik.models import irb1100, irb1100_dh_rows, planar, ur3, ur5, ur10


@pytest.mark.parametrize(("call", "message"), [
    (lambda: irb1100("580"), "Expected variant to be one of '0.475', '0.58', got '580'"),
    (lambda: irb1100(0.58), "Expected variant to be one of '0.475', '0.58', got 0.58 (a float); "
                            "pass variant='0.58'"),
    (lambda: irb1100_dh_rows("0.475", "craig"),
     "Expected convention to be one of 'modified', 'standard', got 'craig'"),
    (lambda: irb1100_dh_rows("0.58", "Standard"),
     "Expected convention to be one of 'modified', 'standard', got 'Standard'; "
     "pass convention='standard'"),
    (lambda: ur5("URDF"), "Expected inertials to be one of 'published', 'urdf', got 'URDF'; "
                          "pass inertials='urdf'"),
    (lambda: ur3(None), "Expected inertials to be one of 'published', 'urdf', got None "
                        "(a NoneType)"),
    (lambda: ur10("cad"), "Expected inertials to be one of 'published', 'urdf', got 'cad'$"),
    (lambda: planar(3), r"Expected lengths to be a sequence of link lengths in m, one per "
                        r"joint \(e.g. planar\(\[0.5, 0.4\]\) for a 2R arm\), got 3"),
])
def test_unaccepted_value_lists_the_accepted_ones(call, message):
    pattern = message if message.endswith("$") or "\\(" in message else re.escape(message)
    with pytest.raises(ValueError, match=pattern):
        call()


def test_accepted_values_still_build_the_models():
    assert irb1100("0.475").name == "IRB 1100-4/0.475"
    assert irb1100_dh_rows("0.58", "standard").shape == (6, 4)
    assert ur5("urdf").n_joints == 6
    assert planar([0.5, 0.4]).n_joints == 2
