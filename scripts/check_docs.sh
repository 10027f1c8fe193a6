#!/usr/bin/env bash
# Checks that the repository's text describes the project as it is: the docs, READMEs and the
# C++ / CMake / YAML / shell sources must not speak of how the work was organised (work
# sessions, who did what, issue numbers) nor point at paths outside the repository, and the
# generated result tables in docs/*.md must match the committed JSON (scripts/doc_tables.py).
# Prints file:line: text for every hit and exits 1 if there is any.
set -euo pipefail
cd "$(dirname "$0")/.."

# Words no file may contain (extended regular expressions, matched case-insensitively).
forbidden=(
  '\bsessions?\b'
  '\bhelper [0-9]'
  '\bthe l[e]ad\b'
  '\.\./shared'
  '\breference\.md'
  'notes/b[i]n'
  'quiet\.sh'
  '/work/'
  'issue #?[0-9]+'
)
# Words only docs prose may not contain (code blocks and `code spans` may: a C++ helper is fine).
prose_only=('\bhelpers?\b')

self=scripts/check_docs.sh
docs=()
sources=()
while IFS= read -r -d '' file; do
  [[ -f $file && $file != "$self" ]] || continue
  case $file in
    README.md | results/README.md | docs/*.md) docs+=("$file") ;;
    *.cpp | *.h | *.cmake | */CMakeLists.txt | CMakeLists.txt | *.yaml | *.yml | *.sh | .ci/*)
      sources+=("$file") ;;
  esac
done < <(git ls-files -z --cached --others --exclude-standard -- \
  README.md results/README.md 'docs/*.md' '*.cpp' '*.h' '*.cmake' '*CMakeLists.txt' \
  '*.yaml' '*.yml' '*.sh' '.ci/*')

pattern=$(IFS='|'; echo "${forbidden[*]}")
prose=$(IFS='|'; echo "${prose_only[*]}")
status=0

if ((${#docs[@]} + ${#sources[@]} > 0)) &&
  grep -nHiE -- "$pattern" "${docs[@]}" "${sources[@]}"; then
  status=1
fi

# Docs prose: drop fenced code blocks and inline code spans, keep file:line.
if ((${#docs[@]} > 0)); then
  prose_hits=$(awk '
    FNR == 1 { fenced = 0 }
    /^[[:space:]]*```/ { fenced = !fenced; next }
    !fenced { line = $0; gsub(/`[^`]*`/, "", line); print FILENAME ":" FNR ":" line }
  ' "${docs[@]}" | grep -iE -- "^[^:]*:[0-9]+:.*(${prose})" || true)
  if [[ -n $prose_hits ]]; then
    echo "$prose_hits"
    status=1
  fi
fi

if ((status != 0)); then
  echo "check_docs.sh: the lines above name work sessions, people's roles, issue numbers or" \
    "paths outside the repository; describe the project itself instead" >&2
fi

# Every repository path a doc names (`forest/train.h`, a link) must exist, so moved files show up.
if ((${#docs[@]} > 0)) && ! /usr/bin/python3 - "${docs[@]}" <<'PY'; then
import os, re, sys
folders = "core|bodymodels|render|scenes|forest|metrics|methods|benchmarks|cli|python|scripts|cmake|docs|results"
path = re.compile(r"(?<![\w/.<-])((?:" + folders + r")/[\w./-]*\w\.(?:h|cpp|md|yaml|sh|cmake|json|py|supp|dict))\b")
link = re.compile(r"\]\(([^)#:]+)(?:#[^)]*)?\)")
bad = 0
for doc in sys.argv[1:]:
    here = os.path.dirname(doc)
    for number, line in enumerate(open(doc, encoding="utf-8"), 1):
        names = [m.group(1) for m in path.finditer(line)]
        names += [os.path.normpath(os.path.join(here, m.group(1))) for m in link.finditer(line)]
        for name in names:
            if not os.path.exists(name) and not os.path.exists(os.path.join(here, name)):
                print(f"{doc}:{number}: names {name}, which does not exist")
                bad = 1
sys.exit(bad)
PY
  status=1
fi

/usr/bin/python3 scripts/doc_tables.py --check || status=1
exit "$status"
