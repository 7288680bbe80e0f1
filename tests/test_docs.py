"""Every public function and class of aerotraj documents itself and each of its parameters."""

import importlib
import inspect
import pkgutil
import re

import pytest

import aerotraj

SKIP_PARAMS = {"self", "cls", "args", "kwargs"}


def public_modules():
    for info in pkgutil.walk_packages(aerotraj.__path__, "aerotraj."):
        name = info.name
        if any(part.startswith("_") for part in name.split(".")) or ".apps" in name:
            continue
        yield importlib.import_module(name)


def public_callables():
    seen = set()
    for module in public_modules():
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)) or id(obj) in seen:
                continue
            seen.add(id(obj))
            yield f"{obj.__module__}.{obj.__qualname__}", obj


CALLABLES = sorted(public_callables(), key=lambda item: item[0])


@pytest.mark.parametrize("name, obj", CALLABLES, ids=[n for n, _ in CALLABLES])
def test_public_api_is_documented(name, obj):
    doc = inspect.getdoc(obj)
    assert doc, f"{name} has no docstring"
    target = obj.__init__ if inspect.isclass(obj) and "__init__" in vars(obj) else obj
    try:
        params = inspect.signature(target).parameters
    except (TypeError, ValueError):
        return
    bases = inspect.getmro(obj) if inspect.isclass(obj) else (obj,)
    text = "\n".join(inspect.getdoc(b) or "" for b in bases if b.__module__.startswith("aerotraj"))
    text += inspect.getdoc(target) or ""
    missing = [p for p in params if p not in SKIP_PARAMS and not re.search(rf"\b{re.escape(p)}\b", text)]
    assert not missing, f"{name}: parameters not documented: {missing}"


def test_every_module_has_a_docstring():
    for module in public_modules():
        assert module.__doc__, f"{module.__name__} has no module docstring"
