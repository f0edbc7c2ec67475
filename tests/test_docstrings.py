"""Every public function, method and class of rvcomp has a numpy-style docstring.

Public: a name without a leading underscore, at module level or inside a
public class, in every module of ``rvcomp/``. A function or method
with two or more parameters (besides ``self``/``cls``) must document them in a
``Parameters`` section.
"""

import ast
import pathlib

import pytest

PACKAGE = pathlib.Path(__file__).resolve().parents[1] / "rvcomp"
MODULES = sorted(PACKAGE.rglob("*.py"))


def _public_definitions(tree, prefix=""):
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            if node.name.startswith("_"):
                continue
            yield prefix + node.name, node
            if isinstance(node, ast.ClassDef):
                yield from _public_definitions(node, f"{prefix}{node.name}.")


def _parameter_names(function) -> list[str]:
    args = function.args
    names = [a.arg for a in (*args.posonlyargs, *args.args, *args.kwonlyargs)]
    names += [a.arg for a in (args.vararg, args.kwarg) if a is not None]
    return [n for n in names if n not in ("self", "cls")]


def _problems(source: str, label: str) -> list[str]:
    found = []
    for name, node in _public_definitions(ast.parse(source)):
        doc = ast.get_docstring(node)
        where = f"{label}:{node.lineno} {name}"
        if doc is None:
            found.append(f"{where}: no docstring")
        elif (not isinstance(node, ast.ClassDef) and len(_parameter_names(node)) >= 2
              and "Parameters\n----------" not in doc):
            found.append(f"{where}: {len(_parameter_names(node))} parameters, no Parameters "
                         "section")
    return found


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE.parent)))
def test_public_api_is_documented(path):
    problems = _problems(path.read_text(encoding="utf-8"), str(path.relative_to(PACKAGE.parent)))
    assert not problems, "\n".join(problems)


def test_the_check_finds_an_undocumented_method_and_a_missing_parameters_section():
    source = ('def f(a, b):\n    """One line."""\n\n\nclass C:\n    """A class."""\n\n'
              '    def g(self):\n        return 1\n\n    def h(self, x):\n'
              '        """One parameter needs no section."""\n\n\n'
              'def _private(x, y):\n    pass\n')
    assert [name for name, _ in _public_definitions(ast.parse(source))] == ["f", "C", "C.g",
                                                                           "C.h"]
    assert _problems(source, "sample") == [
        "sample:1 f: 2 parameters, no Parameters section", "sample:8 C.g: no docstring"]
