"""sclint as a language server (``sclint lsp``, over stdio), for the editors clangd serves.

The findings of the C++ files the editor has open are published as diagnostics, from
the editor's text: an unsaved buffer goes to clang as an unsaved file
(``Request.unsaved``), never into the facts cache.  Each analysis is the command line's
(``sclint.session``): the compile database found as ``sclint check`` finds it (the
workspace folder being the current folder), every TU of it analyzed (the others from
the shared facts cache), and the findings from the one pipeline (``lint``), so
whole-model findings (an unreachable state, an unused event) follow an edit into every
open file they land in.

On top: hover on a state's or an event's name (its place in the hierarchy, its
reactions, the findings about it), code actions (a ``NOSCLINT`` comment; the missing
``react()`` declaration), and the diagram of a machine (the ``sclint.diagram`` command,
offered as a code lens on each machine).  Nothing here touches libclang: positions are
matched to the model's locations.

One module a feature, as clangd's and ruff's servers are laid out:

- ``analysis``: the client's settings, and one run over the open documents' text (a
  ``Snapshot``);
- ``positions``: the model's (1-based line, byte column) against LSP's (0-based,
  UTF-16), URIs against paths;
- ``diagnostics``: findings as diagnostics;
- ``hover``: what is under the cursor, and what hovering over it shows;
- ``actions``: the code actions (quick fixes);
- ``commands``: the ``sclint.diagram`` command and the code lenses that offer it;
- ``server``: the protocol (pygls), the debounce, and ``serve()``.
"""
