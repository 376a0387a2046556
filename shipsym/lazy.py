"""Names a module exports but imports when first used (PEP 562), so that importing it stays quick."""
from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any


def lazy_exports(owner: str, namespace: dict[str, Any],
                 names: Mapping[str, tuple[str, str | None]]) -> Callable[[str], Any]:
    """The module `__getattr__` of `owner` for `names` ({exported name: (module, attribute)}, attribute None
    for the module itself): imports the module on first use and keeps the value in `namespace` (the module's
    globals)."""
    def __getattr__(name: str) -> Any:
        if name in names:
            module, attribute = names[name]
            imported = importlib.import_module(module)
            value = imported if attribute is None else getattr(imported, attribute)
            namespace[name] = value
            return value
        raise AttributeError(f"module {owner!r} has no attribute {name!r}")

    return __getattr__
