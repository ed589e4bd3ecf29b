"""Text signatures for the compiled core, so that inspect.signature, help() and Jupyter show each
function's real parameters and defaults (the py::arg names and defaults of python/src) instead of
failing: CPython reads a builtin's signature from its doc when the doc starts "name(...)\\n--\\n\\n".
drlf/__init__.py hands `rewrite` to _drlf._install_text_signatures once, at import.

The functions that take a view's keywords as **kwargs (drlf.View, View.replace, LightField.render,
resolve_view, desired_camera) list them: the view schema's keywords (drlf.schema("view")), each
keyword-only with default None (a field not given keeps the view's value).
"""

import ast

# The functions whose **kwargs are exactly the view's keywords.
VIEW_KEYWORD_FUNCTIONS = {"View.__init__", "View.replace", "LightField.render",
                          "LightField.resolve_view", "LightField.desired_camera"}


def _split_top_level(text):
    """Splits a parameter list at its top-level commas (not inside brackets or quotes)."""
    parts, depth, quote, start = [], 0, None, 0
    for i, ch in enumerate(text):
        if quote:
            if ch == quote and text[i - 1] != "\\":
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(text[start:i].strip())
            start = i + 1
    if text[start:].strip():
        parts.append(text[start:].strip())
    return parts


def _parameters(signature_line):
    """'(self: T, view: object = None, *, weights: bool = False, **kwargs) -> object' ->
    ['self', 'view=None', '*', 'weights=False', '**kwargs']."""
    depth = 0
    for end, ch in enumerate(signature_line):
        depth += ch == "("
        depth -= ch == ")"
        if depth == 0 and ch == ")":
            break
    out = []
    for p in _split_top_level(signature_line[1:end]):
        if p.startswith("*") or p == "/":
            out.append(p.split(":")[0].strip())
            continue
        # pybind11 writes "name: type = default"; a type never holds " = ".
        head, has_default, default = p.partition(" = ")
        name = head.split(":")[0].strip()
        if has_default:
            try:
                ast.literal_eval(default)
            except (ValueError, SyntaxError):
                default = "..."  # not a literal (a C++ object's repr): shown as ...
        else:
            default = None
        out.append(f"{name}={default}" if default is not None else name)
    return out


def _view_keywords():
    from . import _drlf
    seen = []
    for row in _drlf.schema("view"):
        if row["keyword"] and row["keyword"] not in seen:
            seen.append(row["keyword"])
    return seen


def rewrite(qualname, doc):
    """The doc of `qualname` ("open", "LightField.render") with its text signature first, or None
    to leave it (overloaded functions). Methods keep a plain `self` (not CPython's `$self`: a
    pybind11 function's __self__ is set, so inspect would drop it twice on a bound method)."""
    name = qualname.split(".")[-1]
    if "Overloaded function." in doc.split("\n", 2)[1:2] or not doc.startswith(name + "("):
        return None
    first, _, rest = doc.partition("\n")
    if first.endswith(")") and rest.startswith("--\n"):
        return None  # installed already (drlf imported again)
    params = _parameters(first[len(name):])
    if qualname in VIEW_KEYWORD_FUNCTIONS and "**kwargs" in params:
        i = params.index("**kwargs")
        keywords = [f"{k}=None" for k in _view_keywords() if k not in params]
        star = [] if "*" in params[:i] or any(p.startswith("*") for p in params[:i]) else ["*"]
        params[i:i + 1] = star + keywords
    return f"{name}({', '.join(params)})\n--\n\n{doc}"
