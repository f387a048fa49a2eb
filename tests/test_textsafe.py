"""Text from suppliers made safe for terminals, logs, the PDF and name comparisons."""

from forkride.textsafe import console_safe, has_control, normalise_name, text_flags, visible


def test_console_safe_escapes_every_control_character():
    s = "a\x00b\nc\rd\te\x1b[31mf\x7fg\x85h\x9b"
    out = console_safe(s)
    assert out == "a\\x00b\\nc\\rd\\te\\x1b[31mf\\x7fg\\x85h\\x9b"
    assert not has_control(out)
    assert console_safe("Müller & Söhne <b>") == "Müller & Söhne <b>"  # ordinary text untouched


def test_visible_shows_bidi_and_zero_width_characters():
    assert visible("Evil\u202eoC") == "Evil<U+202E>oC"
    assert visible("Soft\u200bGrip\ufeff") == "Soft<U+200B>Grip<U+FEFF>"
    assert visible("\u2066x\u2069") == "<U+2066>x<U+2069>"
    assert console_safe("x\u202e") == "x<U+202E>"


def test_text_flags_name_the_kinds():
    assert text_flags("plain") == []
    assert text_flags("a\u202eb\u200bc\x1b") == ["bidi", "invisible", "control"]


def test_normalise_name_makes_look_alikes_equal():
    base = normalise_name("SoftGrip Elastomers")
    for variant in ["SoftGrip\u200b Elastomers", "  softgrip   ELASTOMERS ", "SoftGrip\u00a0Elastomers",
                    "\uff33oftGrip Elastomers", "SoftGrip\tElastomers\n"]:
        assert normalise_name(variant) == base, variant
    assert normalise_name("   ") == "" and normalise_name("\u200b\u2060") == ""
    assert normalise_name("SoftGrip Elastomer") != base
