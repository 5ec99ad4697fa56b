"""Pieces of the extractor that work on plain data."""

from sclint.analyzer.tokens import split_template_args


def test_split_template_args_follows_nesting_and_closing_shifts():
    assert split_template_args("A , mpl :: list < X , Y > , Z > :".split()) == [
        ["A"],
        ["mpl", "::", "list", "<", "X", ",", "Y", ">"],
        ["Z"],
    ]
    # ">>" closes the inner list and ours at once
    assert split_template_args("A , B :: orthogonal < 2 >> {".split()) == [
        ["A"],
        ["B", "::", "orthogonal", "<", "2", ">"],
    ]


def tokens(text: str) -> list[str]:
    return text.split()


def test_member_types_reads_typedef_and_using_after_function_bodies():
    from sclint.analyzer.tokens import member_types

    body = tokens(
        "struct S : B { explicit S ( int c ) : B ( c ) { } typedef sc :: transition < E , T > reactions ; "
        "public : using other = mpl :: list < A , B > ; void f ( ) ; }"
    )
    found = [(name, written) for name, _, written in member_types(body)]
    assert found == [
        ("reactions", tokens("sc :: transition < E , T >")),
        ("other", tokens("mpl :: list < A , B >")),
    ]


def test_template_use_and_macro_declarations():
    from sclint.analyzer.tokens import declared_by_macros, functions_named, parameter_type, template_use

    deferral = tokens(":: boost :: statechart :: deferral < ev :: Frame >")
    assert template_use(deferral) == ("deferral", [["ev", "::", "Frame"]])
    assert template_use(tokens("a :: b")) == ("b", [])
    assert template_use(tokens("& f")) is None
    scope = tokens("struct H { EVENT ( Dial ) EVENT ( Hang ) int x ; f ( y ) ; }")
    # any NAME( X ) heading a member counts: the names only qualify otherwise undeclared ones
    assert declared_by_macros(scope, 2) == {"Dial", "Hang", "y"}
    react = tokens("sc :: result react ( const ev :: Frame & e ) { return transit < Idle > ( ) ; }")
    ((params, body),) = functions_named(react, "react")
    assert parameter_type(params) == tokens("ev :: Frame")
    assert body == tokens("return transit < Idle > ( ) ;")


def test_wrapper_parameters_bind_packs_to_the_remaining_arguments():
    from sclint.analyzer.recover import parameters, substituted

    bound = parameters(tokens("template < class S , class P , class ... T > struct W"), [["A"], ["M"], ["X"], ["h"]])
    assert bound == {"S": [["A"]], "P": [["M"]], "T": [["X"], ["h"]]}
    assert substituted([["S"], ["P"], ["T", "..."]], bound) == [["A"], ["M"], ["X"], ["h"]]


def test_a_directive_ends_at_the_first_line_end_no_backslash_continues():
    from sclint.analyzer.tokens import directive_end_offset

    text = b"#define SPARE \\\n  a, \\  \r\n  b\nint x;\n#pragma once"
    assert directive_end_offset(text, 0) == text.index(b"\nint")
    assert directive_end_offset(text, text.index(b"#pragma")) == len(text)


def test_template_argument_spellings_split_at_the_top_level_only():
    from sclint.analyzer.tokens import template_argument_spellings

    spelled = "sc::transition<ns::E, ns::T<A, B>, ns::M, &ns::M::f<ns::E>>"
    assert template_argument_spellings(spelled) == ["ns::E", "ns::T<A, B>", "ns::M", "&ns::M::f<ns::E>"]
    assert template_argument_spellings("ns::Plain") == []


def test_a_templates_parameters_are_replaced_in_its_tokens():
    from sclint.analyzer.recover import replaced

    bound = {"Outer": [["Up", "<", "M", ">"]], "T": [["A"], ["B"]]}
    assert replaced("sc :: transition < Ev , Outer >".split(), bound) == "sc :: transition < Ev , Up < M > >".split()
    assert replaced("mpl :: list < T ... >".split(), bound) == "mpl :: list < A , B >".split()
