"""Message definitions and type hashes of ROS 2 interfaces, as rosbag2 stores them.

A bag's ``ros2msg`` schema holds the *full* definition of a type: the text of its own
``.msg`` file, then each type it depends on (depth first, each once) after a separator
line of 80 ``=`` and ``MSG: pkg/Type``. rosbag2 reads those files from the
``share/<pkg>/msg/`` directories of the ament prefixes; so does :func:`message_definition`,
so that the text in our bags is the text of the installed interfaces. The RIHS01 type
hash comes from the ``.json`` type description that the rosidl build installs next to
the ``.msg`` file (the same hash the generated type support offers on DDS).
"""

from __future__ import annotations

import json
import os
import re
import sys
from functools import lru_cache
from pathlib import Path

SEPARATOR = "=" * 80 + "\n"
PRIMITIVES = frozenset((
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
    "int32", "uint32", "int64", "uint64", "string", "wstring",
))


class TypeDefinitionError(LookupError):
    """An interface's ``.msg`` or ``.json`` file cannot be found in the ament prefixes."""


def ament_prefixes() -> list[Path]:
    """``AMENT_PREFIX_PATH`` entries, then this Python's prefix (the venv install)."""
    paths = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    if Path(sys.prefix) not in paths:
        paths.append(Path(sys.prefix))
    return paths


def _interface_file(type_name: str, suffix: str) -> Path:
    pkg, kind, name = split_type(type_name)
    tried = []
    for prefix in ament_prefixes():
        path = prefix / "share" / pkg / kind / f"{name}{suffix}"
        if path.is_file():
            return path
        tried.append(str(path))
    raise TypeDefinitionError(
        f"no {suffix} file for {type_name}; looked in {', '.join(tried)}. Install the interface "
        f"package {pkg} into a prefix on AMENT_PREFIX_PATH (make setup does this for upfc_ros_msgs)")


def split_type(type_name: str) -> tuple[str, str, str]:
    """``pkg/msg/Type`` or ``pkg/Type`` -> ``(pkg, "msg", Type)``."""
    parts = type_name.split("/")
    if len(parts) == 3:
        return parts[0], parts[1], parts[2]
    if len(parts) == 2:
        return parts[0], "msg", parts[1]
    raise TypeDefinitionError(f"type name {type_name!r} is not of the form pkg/msg/Type")


def dependencies(text: str, package: str) -> list[str]:
    """Nested types named by the fields of a ``.msg`` text, in order, each once, as
    ``pkg/msg/Type``."""
    out: list[str] = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        base = re.sub(r"(\[.*\]|<=\d+)$", "", line.split()[0])
        base = re.sub(r"<=\d+$", "", base)
        if base in PRIMITIVES:
            continue
        if "/" in base:
            pkg, _, name = split_type(base)
        else:
            pkg, name = package, base
        full = f"{pkg}/msg/{name}"
        if full not in out:
            out.append(full)
    return out


@lru_cache(maxsize=None)
def message_definition(type_name: str) -> str:
    """The full ``ros2msg`` definition of ``type_name`` as rosbag2 writes it into a schema."""
    pkg, _, name = split_type(type_name)
    top = _interface_file(type_name, ".msg").read_text()
    parts = [_with_newline(top)]
    seen = {f"{pkg}/msg/{name}"}

    def append(dep_type: str) -> None:
        dep_pkg, _, dep_name = split_type(dep_type)
        text = _interface_file(dep_type, ".msg").read_text()
        parts.append(f"{SEPARATOR}MSG: {dep_pkg}/{dep_name}\n{_with_newline(text)}")
        for sub in dependencies(text, dep_pkg):
            if sub not in seen:
                seen.add(sub)
                append(sub)

    for dep in dependencies(top, pkg):
        if dep not in seen:
            seen.add(dep)
            append(dep)
    return "".join(parts)


def _with_newline(text: str) -> str:
    return text if text.endswith("\n") else text + "\n"


@lru_cache(maxsize=None)
def type_hash(type_name: str) -> str:
    """The ``RIHS01_...`` hash of ``type_name`` from its installed ``.json`` type description."""
    pkg, _, name = split_type(type_name)
    path = _interface_file(type_name, ".json")
    full = f"{pkg}/msg/{name}"
    for entry in json.loads(path.read_text()).get("type_hashes", []):
        if entry.get("type_name") == full:
            return str(entry["hash_string"])
    raise TypeDefinitionError(f"{path}: no type_hashes entry for {full}")


def split_definition(text: str) -> dict[str, str]:
    """A full definition back into ``{pkg/Type: text}`` (the first entry is the top type,
    keyed ``""``)."""
    out: dict[str, str] = {}
    chunks = text.split(SEPARATOR)
    out[""] = chunks[0]
    for chunk in chunks[1:]:
        head, _, body = chunk.partition("\n")
        out[head.removeprefix("MSG: ").strip()] = body
    return out
