#!/usr/bin/env python3
"""Prints the validation clips of a training config (train.val_data), one absolute path a line.

Usage: val_clips.py CONFIG.yaml
Relative entries are resolved against the config's folder, as `motron-sim train` does; a folder
entry stands for every clip file under it (.bvh, .bvh.gz, .txt, .txt.gz, .mclip), sorted, as
`motron-sim evaluate --protocol stride:S` scans a folder. A missing entry, an empty list or two
clips with the same file name (scripts/results.sh links them into one folder) is an error naming
the config. Reads the YAML with PyYAML when installed, else with a parser of the block and flow
lists this one field uses. Python 3 standard library otherwise.
"""
import os
import re
import sys

CLIP_EXTS = (".bvh", ".bvh.gz", ".txt", ".txt.gz", ".mclip")


def unquote(v):
    v = v.strip()
    if len(v) >= 2 and v[0] == v[-1] and v[0] in "'\"":
        return v[1:-1]
    return v


def strip_comment(line):
    # A '#' starts a comment at the line start or after a space (outside quotes; paths here
    # have none).
    m = re.search(r"(^|\s)#", line)
    return line[:m.start()] if m else line


def val_data_plain(text, where):
    """train.val_data of a config without PyYAML: block lists (- item) and flow lists ([a, b])."""
    lines = [strip_comment(l).rstrip() for l in text.splitlines()]
    in_train, train_indent = False, 0
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        indent = len(line) - len(line.lstrip())
        key = line.strip()
        if indent == 0:
            in_train = key == "train:" or key.startswith("train: ")
            continue
        if not in_train or not key.startswith("val_data:"):
            continue
        train_indent = indent
        rest = key[len("val_data:"):].strip()
        if rest.startswith("["):
            if not rest.endswith("]"):
                sys.exit(f"{where}:{i + 1}: train.val_data: a flow list must end on its line")
            return [unquote(x) for x in rest[1:-1].split(",") if x.strip()]
        if rest:
            return [unquote(rest)]
        items = []
        for j in range(i + 1, len(lines)):
            l = lines[j]
            if not l.strip():
                continue
            ind = len(l) - len(l.lstrip())
            if ind < train_indent or (ind == train_indent and not l.lstrip().startswith("- ")):
                break
            if not l.lstrip().startswith("- "):
                sys.exit(f"{where}:{j + 1}: train.val_data: expected a '- path' item")
            items.append(unquote(l.lstrip()[2:]))
        return items
    return []


def val_data(path):
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        sys.exit(f"{path}: {e.strerror}")
    try:
        import yaml  # noqa: PLC0415 (optional)
    except ImportError:
        return val_data_plain(text, path)
    doc = yaml.safe_load(text) or {}
    v = (doc.get("train") or {}).get("val_data") or []
    if isinstance(v, str):
        v = [v]
    if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
        sys.exit(f"{path}: train.val_data: expected a list of paths")
    return v


def clips_of(entry):
    if os.path.isdir(entry):
        out = []
        for root, _, files in os.walk(entry):
            out += [os.path.join(root, f) for f in files if f.endswith(CLIP_EXTS)]
        return sorted(out)
    return [entry]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.strip().splitlines()[2])
    cfg = sys.argv[1]
    base = os.path.dirname(os.path.abspath(cfg))
    entries = val_data(cfg)
    if not entries:
        sys.exit(f"{cfg}: train.val_data is empty or missing")
    seen = {}
    for e in entries:
        p = os.path.normpath(os.path.join(base, os.path.expanduser(e)))
        if not os.path.exists(p):
            sys.exit(f"{cfg}: train.val_data: {e}: no such file or folder ({p})")
        for c in clips_of(p):
            name = os.path.basename(c)
            if name in seen and seen[name] != c:
                sys.exit(f"{cfg}: train.val_data: two clips named {name} ({seen[name]}, {c})")
            if name not in seen:
                seen[name] = c
                print(c)
    if not seen:
        sys.exit(f"{cfg}: train.val_data: no clip files in {', '.join(entries)}")


if __name__ == "__main__":
    main()
