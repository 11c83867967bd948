"""Linear formulas as the data files write them (paper Equation 3.1 and Tables 3.2-3.13)."""

from __future__ import annotations

import pytest

from app.grammar.formulas import FormulaError, Linear, parse

KNOWN = {"en_en", "en_ex", "ft_ft", "ex_ex", "s", "tr_n", "tr_g", "ps_pi", "en.x", "en.y", "or.y", "or.x", "p1.x"}


def resolve(name: str) -> Linear:
    if name not in KNOWN:
        raise FormulaError(f"unknown name {name!r}")
    if name == "s":
        return Linear({}, -1.0)  # the side sign, a constant
    return Linear({name: 1.0})


def as_tuple(form: Linear) -> tuple[dict[str, float], float]:
    return dict(form.coef), form.const


@pytest.mark.parametrize(
    ("text", "coef", "const"),
    [
        ("0", {}, 0.0),
        ("2.5", {}, 2.5),
        ("en_en", {"en_en": 1.0}, 0.0),
        ("0.5*en_en", {"en_en": 0.5}, 0.0),
        ("en_en*0.5", {"en_en": 0.5}, 0.0),
        ("en_en + 2*en_ex", {"en_en": 1.0, "en_ex": 2.0}, 0.0),
        ("tr_n - tr_g", {"tr_n": 1.0, "tr_g": -1.0}, 0.0),
        ("en.x + s*0.5*(ft_ft - ex_ex)", {"en.x": 1.0, "ft_ft": -0.5, "ex_ex": 0.5}, 0.0),
        ("-en_en", {"en_en": -1.0}, 0.0),
        ("+en_en", {"en_en": 1.0}, 0.0),
        ("-(en_en - 3)", {"en_en": -1.0}, 3.0),
        ("2*(3*(en_en + 1) - (en_ex - 2))", {"en_en": 6.0, "en_ex": -2.0}, 10.0),
        ("en_en / 2", {"en_en": 0.5}, 0.0),
        ("(en_en + en_ex) / 4", {"en_en": 0.25, "en_ex": 0.25}, 0.0),
        ("en_en / (1 + 1)", {"en_en": 0.5}, 0.0),
        ("en.y + 2", {"en.y": 1.0}, 2.0),
        ("or.y + 0.5*ps_pi", {"or.y": 1.0, "ps_pi": 0.5}, 0.0),  # `or` is a Python keyword
        ("0.75*or.x + 0.25*p1.x", {"or.x": 0.75, "p1.x": 0.25}, 0.0),
        ("en_en - en_en + 1", {}, 1.0),  # cancelling terms disappear
        ("0*en_en", {}, 0.0),
        ("  en_en  ", {"en_en": 1.0}, 0.0),
        ("1e-3*en_en", {"en_en": 0.001}, 0.0),
    ],
)
def test_parse_linear_forms(text: str, coef: dict[str, float], const: float) -> None:
    form = parse(text, resolve)
    got_coef, got_const = as_tuple(form)
    assert got_coef.keys() == coef.keys()
    for k, v in coef.items():
        assert got_coef[k] == pytest.approx(v, abs=1e-15)
    assert got_const == pytest.approx(const, abs=1e-15)


@pytest.mark.parametrize(
    ("text", "values", "expected"),
    [
        ("en_en + 2*en_ex", {"en_en": 33.3, "en_ex": 31.3}, 95.9),
        ("en.x + s*0.5*(ft_ft - ex_ex)", {"en.x": 16.0, "ft_ft": 104.0, "ex_ex": 92.0}, 10.0),
        ("(tr_n - tr_g) / 2 + 1", {"tr_n": 67.0, "tr_g": 56.0}, 6.5),
    ],
)
def test_evaluate(text: str, values: dict[str, float], expected: float) -> None:
    assert parse(text, resolve).evaluate(values) == pytest.approx(expected, abs=1e-12)


def test_substitute_composes_forms() -> None:
    """Composing relations: replacing a point by its own form gives one form over measurements."""
    en_x = parse("0.5*en_en", resolve)
    ex_x = parse("en.x + en_ex", resolve)
    assert as_tuple(ex_x.substitute({"en.x": en_x})) == ({"en_ex": 1.0, "en_en": 0.5}, 0.0)


@pytest.mark.parametrize(
    ("text", "why"),
    [
        ("en_en*en_ex", "multiplies two non-constant terms"),
        ("(en_en + 1)*(en_ex - 1)", "multiplies two non-constant terms"),
        ("en.x*en.y", "multiplies two non-constant terms"),
        ("en_en / en_ex", "divides by a non-constant or zero"),
        ("en_en / 0", "divides by a non-constant or zero"),
        ("en_en / (2 - 2)", "divides by a non-constant or zero"),
        ("en_en ** 2", "unsupported syntax"),
        ("abs(en_en)", "unsupported syntax"),
        ("en_en if 1 else 2", "unsupported syntax"),
        ("en_en > 1", "unsupported syntax"),
        ("'en_en'", "unsupported syntax"),
        ("True", "unsupported syntax"),
        ("en.z", "unsupported syntax"),
        ("en.x.y", "unsupported syntax"),
        ("en_en % 2", "unsupported syntax"),
        ("en_en +", "cannot parse"),
        ("", "cannot parse"),
        ("2 en_en", "cannot parse"),
        ("or + 1", "cannot parse"),
    ],
)
def test_rejects_non_linear_or_unsupported(text: str, why: str) -> None:
    with pytest.raises(FormulaError) as info:
        parse(text, resolve)
    message = str(info.value)
    assert why in message
    assert repr(text) in message


@pytest.mark.parametrize("text", ["zz", "en_en + zz", "2*(ft_ft - qq.x)"])
def test_rejects_unknown_names(text: str) -> None:
    with pytest.raises(FormulaError, match="unknown name"):
        parse(text, resolve)


@pytest.mark.parametrize("text", ["en_en + zz", "2*(ft_ft - qq.x)"])
def test_unknown_name_message_quotes_the_formula(text: str) -> None:
    with pytest.raises(FormulaError) as info:
        parse(text, resolve)
    assert repr(text) in str(info.value)
