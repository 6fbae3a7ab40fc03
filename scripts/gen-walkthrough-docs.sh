#!/usr/bin/env bash
# Regenerates the output sections of docs/walkthroughs/*.md from the real binary.
#
# A page marks each output section with the command that produces it:
#
#   <!-- output: mdplab walkthrough td0 --alpha 0.5 -->
#   ```text
#   ... (replaced by the command's standard output) ...
#   ```
#   <!-- end output -->
#
# The words after `mdplab` are split on spaces, with no shell in between (no quoting, no
# globbing: a word is passed exactly as written), and `--no-pager` is appended. The command
# runs with a UTF-8 locale (the grids draw arrows and shading), NO_COLOR=1, no PAGER and
# stdin from /dev/null; it must exit with 0 and its output must end with a newline and
# contain no ``` line (it would close the fence). tests/cli/test_walkthrough_docs_cli.cpp
# reruns every marked command the same way and fails if a committed page differs, so the
# pages cannot drift from the binary.
#
# A page also links the step-through pages of its runs (`--format html`), marked
#
#   <!-- page: NAME.html = mdplab walkthrough td0 --alpha 0.5 -->
#   ... (replaced by a link to pages/NAME.html) ...
#   <!-- end page -->
#
# The command (split as above, `--format html` appended) writes docs/walkthroughs/pages/NAME.html
# and the block becomes a link to it; the same test checks those files byte for byte.
#
# Usage: scripts/gen-walkthrough-docs.sh [path/to/mdplab]   (default: build/release/mdplab)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/release/mdplab}"
if [[ ! -x "$bin" ]]; then
  echo "gen-walkthrough-docs: no mdplab binary at $bin (run scripts/build.sh first)" >&2
  exit 1
fi
export LC_ALL=C.UTF-8 LANG=C.UTF-8 LC_CTYPE=C.UTF-8 NO_COLOR=1
unset PAGER

fail() {
  echo "gen-walkthrough-docs: $*" >&2
  exit 1
}

out="$(mktemp)"
new="$(mktemp)"
trap 'rm -f "$out" "$new"' EXIT

shopt -s nullglob
pages=(docs/walkthroughs/*.md)
((${#pages[@]} > 0)) || fail "no pages in docs/walkthroughs/"
set -f # from here on, a marked word such as `*` reaches mdplab as written
begin_re='^<!-- output: mdplab (.*) -->$'
page_re='^<!-- page: ([a-z0-9-]+[.]html) = mdplab (.*) -->$'
mkdir -p docs/walkthroughs/pages
for page in "${pages[@]}"; do
  : >"$new"
  lineno=0 open_at=0 page_at=0
  while IFS= read -r line || [[ -n "$line" ]]; do
    lineno=$((lineno + 1))
    if ((page_at > 0)); then
      # Inside a page link: drop the old link, keep the end marker.
      if [[ "$line" == '<!-- end page -->' ]]; then
        printf '%s\n' "$line" >>"$new"
        page_at=0
      fi
      continue
    fi
    if ((open_at > 0)); then
      # Inside a section: drop the old output, keep the end marker.
      if [[ "$line" == '<!-- end output -->' ]]; then
        printf '%s\n' "$line" >>"$new"
        open_at=0
      elif [[ "$line" =~ $begin_re ]]; then
        fail "$page:$lineno: a new output section starts before the one at line $open_at ends"
      fi
      continue
    fi
    printf '%s\n' "$line" >>"$new"
    if [[ "$line" =~ $page_re ]]; then
      file="${BASH_REMATCH[1]}"
      IFS=' ' read -r -a words <<<"${BASH_REMATCH[2]}"
      cmd="mdplab ${words[*]} --format html"
      if ! "$bin" "${words[@]}" --no-pager --format html </dev/null >"$out"; then
        fail "$page:$lineno: \`$cmd\` failed"
      fi
      if ! cmp -s "$out" "docs/walkthroughs/pages/$file"; then
        cat "$out" >"docs/walkthroughs/pages/$file"
        echo "updated docs/walkthroughs/pages/$file"
      fi
      printf '**[Step through this run in a browser](pages/%s)** — `%s`, one file that opens from disk (controls: [the walkthroughs'"'"' index](index.md#step-through-pages)).\n' \
        "$file" "$cmd" >>"$new"
      page_at=$lineno
      continue
    fi
    [[ "$line" =~ $begin_re ]] || continue
    IFS=' ' read -r -a words <<<"${BASH_REMATCH[1]}"
    cmd="mdplab ${words[*]}"
    if ! "$bin" "${words[@]}" --no-pager </dev/null >"$out"; then
      fail "$page:$lineno: \`$cmd\` failed"
    fi
    [[ -s "$out" && -z "$(tail -c 1 "$out")" ]] ||
      fail "$page:$lineno: the output of \`$cmd\` does not end with a newline"
    ! grep -q '^```' "$out" || fail "$page:$lineno: the output of \`$cmd\` has a \`\`\` line"
    {
      printf '```text\n'
      cat "$out"
      printf '```\n'
    } >>"$new"
    open_at=$lineno
  done <"$page"
  ((open_at == 0)) || fail "$page:$open_at: the output section has no <!-- end output --> line"
  ((page_at == 0)) || fail "$page:$page_at: the page link has no <!-- end page --> line"
  if ! cmp -s "$new" "$page"; then
    cp "$new" "$page"
    echo "updated $page"
  fi
done
