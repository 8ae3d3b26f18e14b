#!/usr/bin/env bash
# List C++ functions longer than a limit (default 100 lines) in the non-test sources (issue 19:
# "no function over 100 lines outside tests").
#
# What it counts: for each function definition, the lines from the line holding the function's
# name (the signature; a `template <...>` line above it is not counted) to the line of its closing
# brace, both included. Comments and blank lines inside the body count, as a reader sees them.
# Lambdas and local classes are part of the function that holds them; functions defined inside a
# class body or a namespace are counted on their own.
#
# What it scans: every tracked or new (not ignored) *.cc, *.cpp, *.h, *.hpp file of the
# repository outside tests/ (so build trees, which git ignores, are skipped).
#
# How: a brace-depth scanner (not a compiler): comments, string and character literals (raw
# strings too) and preprocessor lines are blanked first; then a `{` opened directly inside a
# namespace, class/struct/union or extern "C" block whose statement ends in `)` (optionally
# followed by const, noexcept, override, an initialiser list, ...) starts a function.
#
# Usage: scripts/long_functions.sh [LIMIT] [FILE...]
#   Prints "LINES  FILE:LINE  NAME" per function over LIMIT, longest first, then a count.
#   Exits 1 if any function is over the limit, 0 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
limit="${1:-100}"
[[ $# -gt 0 ]] && shift
if [[ $# -gt 0 ]]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files --cached --others --exclude-standard -- \
    '*.cc' '*.cpp' '*.h' '*.hpp' | grep -v '^tests/' | sort -u)
fi
exec /usr/bin/python3 - "$limit" "${files[@]}" <<'PY'
import re
import sys


def blank(src):
    """Blank comments, literals and preprocessor lines, keeping every newline in place."""
    out = []
    i, n = 0, len(src)
    line_start = True
    while i < n:
        c = src[i]
        if line_start and c == '#':
            # Preprocessor directive, with its backslash continuations.
            while i < n and src[i] != '\n':
                if src[i] == '\\' and i + 1 < n and src[i + 1] == '\n':
                    out.append('\n')
                    i += 2
                    continue
                out.append(' ')
                i += 1
            continue
        if c in ' \t':
            out.append(c)
            i += 1
            continue
        line_start = c == '\n'
        if src.startswith('//', i):
            while i < n and src[i] != '\n':
                out.append(' ')
                i += 1
        elif src.startswith('/*', i):
            j = src.find('*/', i + 2)
            j = n if j < 0 else j + 2
            out.extend('\n' if ch == '\n' else ' ' for ch in src[i:j])
            i = j
        elif c == 'R' and src.startswith('R"', i) and not (i > 0 and (src[i - 1].isalnum() or src[i - 1] == '_')):
            k = src.find('(', i + 2)
            delim = ')' + src[i + 2:k] + '"'
            j = src.find(delim, k)
            j = n if j < 0 else j + len(delim)
            out.extend('\n' if ch == '\n' else ' ' for ch in src[i:j])
            out[-1:] = ['"']
            i = j
        elif c == '"' or (c == "'" and not (i > 0 and src[i - 1].isalnum())):
            # A ' after a digit is a digit separator (1'000), not a literal.
            j = i + 1
            while j < n and src[j] != c and src[j] != '\n':
                j += 2 if src[j] == '\\' else 1
            j = min(j + 1, n)
            out.append(c)
            out.extend(' ' for _ in src[i + 1:j - 1])
            out.append(c)
            i = j
        else:
            out.append(c)
            i += 1
    return ''.join(out)


CONTAINER = re.compile(r'^(?:template\s*<.*>\s*)?(?:(?:inline\s+)?namespace\b|extern\s*"\s*"|'
                       r'(?:class|struct|union)\b)', re.S)
CONTROL = {'if', 'for', 'while', 'switch', 'catch', 'do', 'else', 'try', 'return', 'sizeof',
           'decltype', 'alignof', 'static_assert'}
TAIL = re.compile(r'\)\s*(?:const|volatile|noexcept(?:\s*\([^()]*\))?|override|final|mutable|'
                  r'&|&&|throw\s*\(\s*\)|->[^{;]*|\s)*(?::[^;]*)?(?:try)?\s*$', re.S)
# A `{` after `name` in a constructor's initialiser list (`: a_{1}, b_{2} {`) is a member's
# brace initialiser, not the body.
INIT_BRACE = re.compile(r'\)\s*(?:noexcept\s*)?:[^;]*[\w>]\s*$', re.S)


def function_name(stmt):
    """The name before the parameter list: the identifier (or operator) ahead of the first
    '(' at angle/paren depth 0."""
    depth = 0
    for m in re.finditer(r'[<>()]|operator\s*\(\s*\)|operator\s*[^\s\w(]+', stmt):
        tok = m.group(0)
        if tok.startswith('operator'):
            if depth == 0:
                head = re.search(r'([\w:~]*)\s*$', stmt[:m.start()]).group(1)
                return m.start(), head + re.sub(r'\s+', '', tok)
            continue
        if tok == '<':
            depth += 1
        elif tok == '>':
            depth = max(0, depth - 1)
        elif tok == '(' and depth == 0:
            name = re.search(r'((?:[\w~]+(?:<[^()]*?>)?::)*[\w~]+(?:<[^()]*>)?)\s*$', stmt[:m.start()])
            if not name:
                return None
            return name.start(1), name.group(1)
    return None


def scan(path, limit, found):
    with open(path, encoding='utf-8', errors='replace') as f:
        text = blank(f.read())
    # stack entries: 'container', 'function', or 'other' (braces inside a function or an
    # initialiser, enum, ... that are not scanned for definitions).
    stack = []
    stmt_start = 0
    func = None  # (start offset of name, name, depth at open)
    for i, c in enumerate(text):
        if c == '{':
            inside_function = any(s != 'container' for s in stack)
            if inside_function:
                stack.append('other')
                continue
            stmt = text[stmt_start:i].strip()
            kind = 'other'
            if CONTAINER.match(stmt) and '(' not in stmt.split('{')[0].split(':')[0]:
                kind = 'container'
            elif '(' in stmt and INIT_BRACE.search(stmt):
                kind = 'init'
            elif '(' in stmt and TAIL.search(stmt):
                words = re.findall(r'\w+', stmt)
                before_paren = stmt[:stmt.index('(')]
                if words and words[0] not in CONTROL and not re.search(r'(?<![=!<>])=(?!=)', before_paren) \
                        and not stmt.startswith(('enum', 'typedef', 'using')):
                    res = function_name(stmt)
                    if res:
                        kind = 'function'
                        func = (stmt_start + (len(text[stmt_start:i]) - len(text[stmt_start:i].lstrip())) + res[0], res[1], len(stack))
            stack.append(kind)
            if kind != 'init':
                stmt_start = i + 1
        elif c == '}':
            kind = stack.pop() if stack else 'container'
            if kind == 'function' and func and func[2] == len(stack):
                first = text.count('\n', 0, func[0]) + 1
                last = text.count('\n', 0, i) + 1
                lines = last - first + 1
                if lines > limit:
                    found.append((lines, path, first, func[1]))
                func = None
            if kind != 'init' and not any(s != 'container' for s in stack):
                stmt_start = i + 1
        elif c == ';' and not any(s != 'container' for s in stack):
            stmt_start = i + 1
        elif c == ':' and not any(s != 'container' for s in stack):
            # Access specifiers (public:, private:, protected:) end a statement in a class body.
            if re.search(r'\b(public|private|protected)\s*$', text[stmt_start:i]):
                stmt_start = i + 1


limit = int(sys.argv[1])
found = []
for p in sys.argv[2:]:
    scan(p, limit, found)
found.sort(key=lambda r: (-r[0], r[1], r[2]))
for lines, path, line, name in found:
    print(f'{lines:5d}  {path}:{line}  {name}')
print(f'{len(found)} function(s) over {limit} lines in {len(sys.argv) - 2} file(s)')
sys.exit(1 if found else 0)
PY
