"""The layers of meltable_post (the package's doc string; the order is its
LAYERS, bottom first, each the subpackage of that name, with the modules
beside __init__.py on top): a module imports only from its own layer or
from the layers below it, the modules of one layer import each other
without a cycle, and no function is longer than MAX_FUNCTION_LINES lines
(from its `def` to the end of its body).  The checks run on the package
and, to show that they catch each fault, on a small package made here."""
import ast
from pathlib import Path

import meltable_post

PACKAGE = Path(meltable_post.__file__).resolve().parent
MAX_FUNCTION_LINES = 60


def modules(package: Path) -> dict:
    """Dotted name below the package ('' for the package itself) -> file."""
    out = {}
    for f in sorted(package.rglob("*.py")):
        parts = list(f.relative_to(package).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = f
    return out


def layer_of(name: str, layers) -> int:
    """The index of a module's layer: that of its subpackage, len(layers) for the top."""
    first = name.split(".")[0]
    return layers.index(first) if first in layers else len(layers)


def imports(name: str, path: Path, known: dict, root: str) -> set:
    """The modules of the package that a module imports, function-local imports included."""
    here = name.split(".") if name else []
    if path.name != "__init__.py":
        here = here[:-1]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[:len(here) - (node.level - 1)] + (node.module.split(".") if node.module else [])
            elif node.module == root or (node.module or "").startswith(root + "."):
                base = node.module.split(".")[1:]
            else:
                continue
            for alias in node.names:
                target = ".".join(base + [alias.name])
                out.add(target if target in known else ".".join(base))
        elif isinstance(node, ast.Import):
            out |= {".".join(a.name.split(".")[1:]) for a in node.names if a.name.split(".")[0] == root}
    return {m for m in out if m in known and m != name}


def import_graph(package: Path) -> dict:
    known = modules(package)
    return {name: imports(name, path, known, package.name) for name, path in known.items()}


def upward_imports(package: Path, layers) -> list[str]:
    return [f"{m or package.name} ({layer_of(m, layers)}) imports {d or package.name} ({layer_of(d, layers)})"
            for m, deps in sorted(import_graph(package).items()) for d in sorted(deps)
            if layer_of(d, layers) > layer_of(m, layers)]


def cycles_within_layers(package: Path, layers) -> list[list[str]]:
    """The strongly connected groups (Tarjan) of more than one module among the imports within a layer."""
    graph = import_graph(package)
    same = {m: {d for d in deps if layer_of(d, layers) == layer_of(m, layers)} for m, deps in graph.items()}
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in same[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                found.append(sorted(group))

    for v in sorted(same):
        if v not in index:
            visit(v)
    return found


def long_functions(package: Path, limit: int = MAX_FUNCTION_LINES) -> list[str]:
    out = []
    for f in sorted(package.rglob("*.py")):
        for node in ast.walk(ast.parse(f.read_text(), str(f))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > limit:
                    out.append(f"{f.relative_to(package)}:{node.lineno} {node.name}: {n} lines")
    return out


def test_the_subpackages_are_the_layers():
    subpackages = {p.parent.name for p in PACKAGE.glob("*/__init__.py")}
    assert subpackages == set(meltable_post.LAYERS)
    assert not [p for p in PACKAGE.glob("*/*/__init__.py")], "a layer holds modules, not subpackages"


def test_no_module_imports_from_a_higher_layer():
    assert upward_imports(PACKAGE, meltable_post.LAYERS) == []


def test_no_import_cycle_within_a_layer():
    assert cycles_within_layers(PACKAGE, meltable_post.LAYERS) == []


def test_no_function_is_longer_than_the_limit():
    assert long_functions(PACKAGE) == []


def test_the_checks_catch_each_fault(tmp_path):
    pkg = tmp_path / "pkg"
    files = {"__init__.py": "", "cli.py": "from .low import a\n",
             "low/__init__.py": "", "low/a.py": "from . import b\n", "low/b.py": "def f():\n    from .a import x\n",
             "low/c.py": "from ..high import d\n" + "def g():\n" + "    pass\n" * MAX_FUNCTION_LINES,
             "high/__init__.py": "", "high/d.py": "from ..low.c import g\nimport pkg.low.a\n"}
    for name, text in files.items():
        (pkg / name).parent.mkdir(parents=True, exist_ok=True)
        (pkg / name).write_text(text)
    layers = ("low", "high")
    assert upward_imports(pkg, layers) == ["low.c (0) imports high.d (1)"]
    assert cycles_within_layers(pkg, layers) == [["low.a", "low.b"]]
    assert long_functions(pkg) == [f"low/c.py:2 g: {MAX_FUNCTION_LINES + 1} lines"]
    assert import_graph(pkg)["high.d"] == {"low.c", "low.a"}
