"""The house as drawn from its sources (ast, every import including those inside
functions): the layers core <- report <- cad <- gui point one way, nothing inside a
layer imports the top-level modules (cli, painters), no two modules import each
other through any chain, core and report never reach FreeCAD or Qt, and cad uses no
Qt widget (only QtCore: FreeCAD 1.0's TechDraw attaches its views by Qt signals, which
a headless build must let through, cad.drawings.wait_for_views)."""
import ast
import os

ROOT = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "freecad_harmonic")
LAYERS = {"core": 0, "report": 1, "cad": 2, "gui": 3}
#: external modules a layer may not import, the layers below inheriting the ban
FORBIDDEN = {"core": {"FreeCAD", "FreeCADGui", "Part", "PySide", "PySide2", "matplotlib", "Fem", "Mesh"},
             "report": {"FreeCAD", "FreeCADGui", "Part", "PySide", "PySide2", "Fem", "Mesh"},
             "cad": {"FreeCADGui", "PySide.QtGui", "PySide.QtWidgets", "PySide2.QtGui", "PySide2.QtWidgets"}}
#: Qt bindings: their imports are recorded with the Qt module (PySide.QtCore), a ban of
#: the binding bans every module of it
QT = ("PySide", "PySide2", "PySide6")


def _external(target, names=()):
    """The recorded names of an external import: the top-level name, or for a Qt
    binding each Qt module imported (PySide.QtCore)."""
    top = target.split(".")[0]
    if top not in QT:
        return {top}
    if "." in target:
        return {".".join(target.split(".")[:2])}
    return {f"{top}.{n}" for n in names} or {top}


def _banned(name, forbidden):
    return any(name == f or name.startswith(f + ".") for f in forbidden)


def _modules(root=ROOT):
    out = {}
    for folder, _, files in os.walk(root):
        for name in files:
            if name.endswith(".py"):
                path = os.path.join(folder, name)
                dotted = "freecad_harmonic" + path[len(root):-3].replace(os.sep, ".")
                out[dotted[:-len(".__init__")] if dotted.endswith(".__init__") else dotted] = path
    return out


def _imports(modules):
    """{module: (set of package modules, set of external top-level names)}."""
    graph = {}
    for module, path in modules.items():
        package = module if path.endswith("__init__.py") else module.rsplit(".", 1)[0]
        inner, outer = set(), set()
        for node in ast.walk(ast.parse(open(path, encoding="utf-8").read())):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    parts = package.split(".")
                    base = ".".join(parts[:len(parts) - node.level + 1])
                    target = base + ("." + node.module if node.module else "")
                else:
                    target = node.module or ""
                if not target.startswith("freecad_harmonic"):
                    outer |= _external(target, [a.name for a in node.names])
                    continue
                for alias in node.names:
                    inner.add(f"{target}.{alias.name}" if f"{target}.{alias.name}" in modules else target)
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name.startswith("freecad_harmonic"):
                        inner.add(alias.name)
                    else:
                        outer |= _external(alias.name)
        graph[module] = ({m for m in inner if m in modules and m != module}, outer)
    return graph


def _layer(module):
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in LAYERS else None


def test_the_layers_point_one_way_and_stay_off_freecad_below_cad():
    graph = _imports(_modules())
    up, banned = [], []
    for module, (inner, outer) in graph.items():
        mine = _layer(module)
        if mine is None:
            continue
        for other in inner:
            theirs = _layer(other)
            if theirs is None or LAYERS[theirs] > LAYERS[mine]:
                up.append(f"{module} -> {other}")
        banned += [f"{module} imports {name}" for name in sorted(outer) if _banned(name, FORBIDDEN.get(mine, ()))]
    assert not up, up
    assert not banned, banned


def test_no_import_circle():
    graph = {m: inner for m, (inner, _) in _imports(_modules()).items()}
    state, circles = {}, []

    def visit(node, path):
        state[node] = "open"
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                circles.append(path[path.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt, path + [nxt])
        state[node] = "done"

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])
    assert not circles, circles


def test_the_checker_sees_a_lazy_arrow_up_and_an_external_import(tmp_path):
    """The reader on a made-up package: an import inside a function counts, relative
    imports resolve, external names are kept (the checks above could fail)."""
    pkg = tmp_path / "freecad_harmonic"
    (pkg / "core").mkdir(parents=True)
    (pkg / "cad").mkdir()
    for init in (pkg, pkg / "core", pkg / "cad"):
        (init / "__init__.py").write_text("")
    (pkg / "core" / "a.py").write_text("def f():\n    from ..cad import b\n")
    (pkg / "cad" / "b.py").write_text("from ..core import a\nimport FreeCAD\n")
    graph = _imports(_modules(str(pkg)))
    assert "freecad_harmonic.cad.b" in graph["freecad_harmonic.core.a"][0]
    assert "freecad_harmonic.core.a" in graph["freecad_harmonic.cad.b"][0]
    assert "FreeCAD" in graph["freecad_harmonic.cad.b"][1]
