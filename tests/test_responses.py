"""double_pendulum_with_responses.al: alrun's results equal Autolev's typed responses.

The script's comments hold Autolev's responses (``% -> NAME = expression``), a small
golden transcript; every one is compared symbolically with the result alrun echoes.
"""

from conftest import shared_script
from helpers import read_expression, symbolically_equal
from sympy.physics.vector import Vector

from alrun import api
from alrun.mechanics.functions import kind_of

SCRIPT = "double_pendulum_with_responses.al"  # in ../shared/corpus


def responses():
    found = []
    for line in shared_script(SCRIPT).read_text().splitlines():
        if line.startswith("% -> "):
            name, text = line[5:].split("=", 1)
            found.append((name.strip(), text.strip()))
    return found


def equal(a, b, frame) -> bool:
    if kind_of(a) == "vector" or kind_of(b) == "vector":
        difference = Vector(0) + a - b
        return all(symbolically_equal(c, 0) for c in difference.to_matrix(frame))
    if kind_of(a) == "matrix":
        return all(symbolically_equal(x, y) for x, y in zip(a, b))
    return symbolically_equal(a, b)


def test_every_response_matches():
    model = api.load(shared_script(SCRIPT))
    ws = model.workspace
    echoed = {}
    for result in model.results:
        echoed.setdefault(result.name.upper(), []).append(result.value)
    expected = responses()
    assert len(expected) == 13
    frame = ws.frames["n"]
    for name, text in expected:
        values = echoed[name.upper()]
        target = read_expression(text, ws)
        assert any(equal(v, target, frame) for v in values), name

