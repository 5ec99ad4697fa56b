"""What the types a user wrote name: classes by USR and qualified name, template
arguments through wrapper templates, Boost.Statechart bases seen through CRTP helpers."""

from __future__ import annotations

import re
from collections import deque

from clang import cindex as ci

from sclint.analyzer import libclang
from sclint.analyzer.facts import TypeArg
from sclint.analyzer.statechart import (
    EVENT_TEMPLATE,
    MACHINE_BASES,
    MPL_LIST_END,
    MPL_LIST_ITEM,
    MPL_PADDING,
    ORTHOGONAL_TEMPLATE,
    STATE_BASES,
    is_boost_header,
    is_list_template,
)
from sclint.analyzer.tokens import is_identifier, template_argument_spellings

K = ci.CursorKind
T = ci.TypeKind

CLASS_KINDS = {K.STRUCT_DECL, K.CLASS_DECL, K.CLASS_TEMPLATE}
NAMED_SCOPES = CLASS_KINDS | {
    K.NAMESPACE,
    K.UNION_DECL,
    K.CLASS_TEMPLATE_PARTIAL_SPECIALIZATION,
    K.CXX_METHOD,
    K.FUNCTION_DECL,
    K.FUNCTION_TEMPLATE,
    K.ENUM_DECL,
}
#: The key of a wrapper's parameter pack in a substitution: libclang names no type for
#: the written ``T...``, so the one pack a wrapper has stands for it.
PACK = "..."
TEMPLATE_PARAMETER_KINDS = (K.TEMPLATE_TYPE_PARAMETER, K.TEMPLATE_NON_TYPE_PARAMETER, K.TEMPLATE_TEMPLATE_PARAMETER)


def qualname(cursor: ci.Cursor) -> str:
    parts = []
    while cursor is not None and cursor.kind != K.TRANSLATION_UNIT:
        if cursor.kind in NAMED_SCOPES and cursor.spelling and "(anonymous" not in cursor.spelling:
            parts.append(cursor.spelling)
        cursor = cursor.semantic_parent
    return "::".join(reversed(parts))


def primary(cursor: ci.Cursor) -> ci.Cursor:
    """A class template for any of its specializations, so that Off<A> and Off<B> are Off."""
    tmpl = libclang.specialized_template(cursor)
    while tmpl is not None:
        cursor, tmpl = tmpl, libclang.specialized_template(tmpl)
    return cursor


def strip_sugar(t: ci.Type) -> tuple[ci.Type, ci.Cursor | None]:
    """Look through elaborated types and typedefs; also return the innermost typedef."""
    typedef = None
    for _ in range(32):  # bounded: typedef chains are short, and a bad TU must not loop
        if t.kind == T.ELABORATED:
            t = t.get_named_type()
        elif t.kind == T.TYPEDEF:
            typedef = t.get_declaration()
            t = typedef.underlying_typedef_type
        else:
            break
    return t, typedef


def refs_in(cursor: ci.Cursor, kinds: set) -> deque:
    """Declarations referenced below ``cursor``, in source order, of the given kinds."""
    found: deque[ci.Cursor] = deque()
    for node in cursor.walk_preorder():
        if node.kind in (K.DECL_REF_EXPR, K.TEMPLATE_REF):
            ref = node.referenced
            if ref is not None and ref.kind in kinds:
                found.append(ref if node.kind == K.DECL_REF_EXPR else node)
    return found


#: ``typename Outer< M >::template orthogonal< 1 >`` as clang spells it: a region of a
#: state that depends on template parameters.
DEPENDENT_ORTHOGONAL = re.compile(r"(?:typename )?(?P<outer>.+?)::(?:template )?orthogonal<(?P<region>\d+)>")


def written_type(spelling: str, subst: dict) -> TypeArg:
    """A dependent type as clang spells it (``Outer< M >``, ``M``): a parameter the
    wrapper's arguments give (``subst``, by spelling), else one of the template's own
    (a name), or a class template, its name as written, its USR for the caller to find."""
    spelling = spelling.removeprefix("typename ").removeprefix("template ").strip()
    if spelling in subst:
        return subst[spelling]
    if "<" not in spelling:
        return TypeArg(name=spelling, unresolved=f"template parameter '{spelling}'")
    name = spelling[: spelling.index("<")].strip()
    args = tuple(written_type(a, subst) for a in template_argument_spellings(spelling))
    return TypeArg(name=name, template=name, args=args, unresolved=f"class template '{name}' as written")


def is_templated(arg: TypeArg) -> bool:
    """Whether a written type is a template's: a template parameter, a specialization
    (``Spare< Outer >``) or a region of one (``Outer< M >::orthogonal< 1 >``)."""
    is_parameter = arg.usr is None and (arg.unresolved or "").startswith("template parameter")
    return is_parameter or bool(arg.args) and (arg.usr is not None or arg.template == ORTHOGONAL_TEMPLATE)


class Names:
    """Qualified names by USR: those the facts mention (``recorded``), and a cache."""

    def __init__(self, recorded: dict[str, str]):
        self.recorded = recorded
        self._qualnames: dict[str, str] = {}

    def name_of(self, cursor: ci.Cursor) -> tuple[str, str]:
        """(USR, qualified name) of a declaration the facts mention (recorded in names)."""
        usr = cursor.get_usr()
        name = self.recorded[usr] = self.qualname(cursor, usr)
        return usr, name

    def qualname(self, cursor: ci.Cursor, usr: str | None = None) -> str:
        # cached: walking semantic parents is a dozen libclang calls, and the same few
        # Boost templates are named for every state of a machine
        usr = usr or cursor.get_usr()
        name = self._qualnames.get(usr)
        if name is None:
            name = self._qualnames[usr] = qualname(cursor)
        return name


class TemplateResolver:
    """Written types to ``TypeArg``s, with template parameters replaced through ``subst``
    (a dict from a parameter's USR or spelling to the argument given for it)."""

    def __init__(self, names: Names):
        self.names = names

    def type_arg(self, t: ci.Type, subst: dict, nontype: deque | None = None) -> TypeArg:
        """What a written type names, with template parameters replaced through ``subst``."""
        t, _ = strip_sugar(t)
        decl = t.get_declaration()
        if decl.kind == K.TEMPLATE_TYPE_PARAMETER:
            return subst.get(decl.get_usr()) or TypeArg(
                name=decl.spelling, unresolved=f"template parameter '{decl.spelling}'"
            )
        if decl.kind == K.NO_DECL_FOUND and t.spelling in subst:
            return subst[t.spelling]  # a template type parameter has no declaration cursor
        if decl.kind == K.NO_DECL_FOUND:
            decl = t.get_canonical().get_declaration()
        if decl.kind == K.NO_DECL_FOUND:
            region = DEPENDENT_ORTHOGONAL.fullmatch(t.spelling)
            if region is not None:
                outer = written_type(region["outer"], subst)
                return TypeArg(template=ORTHOGONAL_TEMPLATE, value=int(region["region"]), args=(outer,))
            why = "template parameter" if t.get_canonical().spelling.startswith("type-parameter") else "type"
            return TypeArg(name=t.spelling, unresolved=f"{why} '{t.spelling}'")
        main = primary(decl)
        usr, name = self.names.name_of(main)
        if name == ORTHOGONAL_TEMPLATE:
            return self.orthogonal_arg(decl)
        is_template = main.kind == K.CLASS_TEMPLATE
        if not is_template:
            return TypeArg(usr=usr, name=name)
        args = tuple(self.template_args(t, decl, subst, nontype))
        if name == MPL_LIST_ITEM:
            return self.list_items(args)
        return TypeArg(usr=usr, name=name, template=name, args=args)

    @staticmethod
    def list_items(args: tuple) -> TypeArg:
        """``l_item< size, first, rest >``: a list of ``first`` and the elements of
        ``rest`` (a list, an l_item chain or l_end), in the order Boost sees them; its
        ``name`` says that the list was computed, none of its elements written there."""
        if len(args) == 3:
            first, rest = args[1], args[2]
            if rest.template is not None and is_list_template(rest.template):
                return TypeArg(name=MPL_LIST_ITEM, template=rest.template, args=(first, *rest.args))
            if rest.name == MPL_LIST_END:
                return TypeArg(name=MPL_LIST_ITEM, template="boost::mpl::list", args=(first,))
        return TypeArg(name=MPL_LIST_ITEM, unresolved="a list Boost computes that sclint cannot read")

    def template_args(self, t: ci.Type, decl: ci.Cursor, subst: dict, nontype: deque | None) -> list[TypeArg]:
        """A specialization's arguments, less mpl's padding (``mpl::list<A>`` is ``list<A, na, ...>``)."""
        return [a for a in self._template_args(t, decl, subst, nontype) if a.name != MPL_PADDING]

    def _template_args(self, t: ci.Type, decl: ci.Cursor, subst: dict, nontype: deque | None):
        """As written when the type kept them, else the semantic ones."""
        written = t.get_num_template_arguments()
        is_specialization = decl.kind != K.CLASS_TEMPLATE
        if written < 0 and is_specialization:
            for i in range(decl.get_num_template_arguments()):
                yield self.semantic_arg(decl, i, subst)
            return
        for i in range(max(written, 0)):
            arg_type = t.get_template_argument_type(i)
            if arg_type.spelling.endswith("...") and PACK in subst:
                yield from subst[PACK]  # ``T...`` of a variadic wrapper: the arguments given for T
            elif arg_type.kind != T.INVALID:
                yield self.type_arg(arg_type, subst)
            elif is_specialization and decl.get_template_argument_kind(i) == ci.TemplateArgumentKind.INTEGRAL:
                yield TypeArg(value=decl.get_template_argument_value(i))
            elif is_specialization and decl.get_template_argument_kind(i) == ci.TemplateArgumentKind.DECLARATION:
                yield self.declaration_arg(decl, i)
            else:
                yield self.nontype_arg(nontype, subst)

    def semantic_arg(self, decl: ci.Cursor, i: int, subst: dict) -> TypeArg:
        kind = decl.get_template_argument_kind(i)
        if kind == ci.TemplateArgumentKind.TYPE:
            return self.type_arg(decl.get_template_argument_type(i), subst)
        if kind == ci.TemplateArgumentKind.INTEGRAL:
            return TypeArg(value=decl.get_template_argument_value(i))
        if kind == ci.TemplateArgumentKind.DECLARATION:
            return self.declaration_arg(decl, i)
        return TypeArg(unresolved="non-type template argument")

    @staticmethod
    def declaration_arg(decl: ci.Cursor, i: int) -> TypeArg:
        """``&Machine::OnStop``, a specialization's pointer-to-member argument, by the
        member's qualified name: libclang names no cursor for it, its type's spelling
        does (``transition< EvStop, Idle, Machine, &Machine::OnStop >``)."""
        spelled = template_argument_spellings(decl.type.get_canonical().spelling)
        written = spelled[i].removeprefix("&") if i < len(spelled) else ""
        name = written.split("<")[0]
        if not name or not all(is_identifier(part) for part in name.split("::")):
            return TypeArg(unresolved="non-type template argument")
        return TypeArg(name=name)

    @staticmethod
    def nontype_arg(nontype: deque | None, subst: dict) -> TypeArg:
        """A non-type argument of a dependent type, read from the written declaration."""
        if not nontype:
            return TypeArg(unresolved="non-type template argument")
        ref = nontype.popleft()
        if ref.kind == K.ENUM_CONSTANT_DECL:
            return TypeArg(value=ref.enum_value)
        if ref.kind == K.TEMPLATE_NON_TYPE_PARAMETER:
            return subst.get(ref.get_usr()) or TypeArg(unresolved=f"template parameter '{ref.spelling}'")
        return TypeArg(unresolved=f"non-type template argument '{ref.spelling}'")

    def orthogonal_arg(self, decl: ci.Cursor) -> TypeArg:
        """``Outer::orthogonal<N>``: region N of Outer."""
        if decl.kind == K.CLASS_TEMPLATE or decl.get_num_template_arguments() < 1:
            return TypeArg(template=ORTHOGONAL_TEMPLATE, unresolved="dependent orthogonal<> context")
        outer_base = decl.semantic_parent  # simple_state< Outer, ... >
        outer = self.semantic_arg(outer_base, 0, {}) if outer_base is not None else TypeArg()
        return TypeArg(
            usr=outer.usr,
            name=outer.name,
            template=ORTHOGONAL_TEMPLATE,
            value=decl.get_template_argument_value(0),
            unresolved=outer.unresolved,
        )

    def statechart_base(self, cls: ci.Cursor, subst: dict, depth: int = 0):
        """(template name, arguments, base cursor) of the Boost.Statechart template a
        class derives from.

        Wrapper templates between the class and simple_state/state (the 2013 thesis's
        TimedSimpleState, any CRTP helper) are seen through by substituting their
        parameters with the arguments the class gave them.
        """
        if depth > 8:
            return None
        for base, t, decl, nontype in self.bases(cls):
            name = self.names.qualname(primary(decl))
            if name in STATE_BASES or name in MACHINE_BASES or name == EVENT_TEMPLATE:
                return name, self.template_args(t, decl, subst, nontype), base
            wrapper = self.wrapper(t, decl, subst, nontype)
            found = self.statechart_base(*wrapper, depth + 1) if wrapper is not None else None
            if found is not None:
                return found
        return None

    @staticmethod
    def bases(cls: ci.Cursor):
        """(base cursor, its type, its declaration, the non-type arguments it writes) of
        each base class of ``cls`` that clang knows."""
        for base in cls.get_children():
            if base.kind != K.CXX_BASE_SPECIFIER:
                continue
            t, _ = strip_sugar(base.type)
            decl = t.get_declaration()
            if decl.kind != K.NO_DECL_FOUND:
                yield base, t, decl, refs_in(base, {K.ENUM_CONSTANT_DECL, K.TEMPLATE_NON_TYPE_PARAMETER})

    def wrapper(self, t: ci.Type, decl: ci.Cursor, subst: dict, nontype: deque) -> tuple[ci.Cursor, dict] | None:
        """A base naming a project class template: the template's definition, and the
        substitution of its parameters by the arguments the base gives them."""
        main = primary(decl)
        if main.kind != K.CLASS_TEMPLATE or is_boost_header(main.location.file.name if main.location.file else ""):
            return None
        pattern = main.get_definition() or main
        params = [c for c in pattern.get_children() if c.kind in TEMPLATE_PARAMETER_KINDS]
        count = decl.get_num_template_arguments() if decl.kind != K.CLASS_TEMPLATE else 0
        kinds = [decl.get_template_argument_kind(i) for i in range(count)]
        if decl.kind != K.CLASS_TEMPLATE and ci.TemplateArgumentKind.PACK not in kinds:
            args = [self.semantic_arg(decl, i, subst) for i in range(count)]
        else:  # libclang does not open a pack: the arguments as written
            args = self.template_args(t, decl, subst, nontype)
        # parameters are found by USR (non-type ones) or by name (type parameters);
        # a parameter pack (``class... T``, the last) takes the remaining arguments
        inner: dict[str, TypeArg | tuple[TypeArg, ...]] = {
            key: a for p, a in zip(params, args, strict=False) for key in (p.get_usr(), p.spelling)
        }
        if params and "..." in (t.spelling for t in params[-1].get_tokens()):
            inner[PACK] = tuple(args[len(params) - 1 :])
            inner.pop(params[-1].spelling, None)
        return pattern, inner

    def react_event(self, method: ci.Cursor) -> str | None:
        """The USR of the event a ``react( const E & )`` takes; None: no such parameter."""
        params = [c for c in method.get_children() if c.kind == K.PARM_DECL]
        if len(params) != 1:
            return None
        t = params[0].type
        if t.kind in (T.LVALUEREFERENCE, T.RVALUEREFERENCE, T.POINTER):
            t = t.get_pointee()
        arg = self.type_arg(t, {})
        return arg.usr
