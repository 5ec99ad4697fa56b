"""The template-argument resolver on a tiny translation unit parsed by libclang (the
pieces of the extractor that work on plain data: tests/unit/test_extract.py)."""


def test_resolver_sees_a_variadic_wrappers_pack(tmp_path):
    """The template-argument resolver on a tiny TU: a pack expansion of a wrapper."""
    from clang import cindex

    from sclint.analyzer import libclang
    from sclint.analyzer.templates import Names, TemplateResolver

    source = tmp_path / "w.cpp"
    source.write_text(
        "template< class... A > struct base {};\n"
        "template< class S, class... T > struct W : base< S, T... > {};\n"
        "struct X {}; struct Y {};\n"
        "struct S : W< S, X, Y > {};\n"
    )
    tu = libclang.parse(str(source), ["-x", "c++", "-std=c++17"])
    state = next(c for c in tu.cursor.get_children() if c.spelling == "S" and c.kind == cindex.CursorKind.STRUCT_DECL)
    names = Names({})
    resolver = TemplateResolver(names)
    # base<> is no Boost template: look through W by hand as statechart_base does
    wrapper_base = next(c for c in state.get_children() if c.kind == cindex.CursorKind.CXX_BASE_SPECIFIER)
    decl = wrapper_base.type.get_declaration()
    kinds = [decl.get_template_argument_kind(i) for i in range(decl.get_num_template_arguments())]
    assert cindex.TemplateArgumentKind.PACK in kinds  # why the written arguments are read
    written = resolver.template_args(wrapper_base.type, decl, {}, None)
    assert [a.name for a in written] == ["S", "X", "Y"]
