#!/usr/bin/env bash
# Writes every `pbdvr ... --help` page (the top level, each group and each subcommand) into
# one file per command in OUT_DIR, so that a change to how commands are wired can be checked
# to leave every flag name, alias, default and help text as it was:
#   scripts/help_pages.sh build/bin/pbdvr /tmp/help.before   # before the change
#   scripts/help_pages.sh build/bin/pbdvr /tmp/help.after    # after it
#   diff -r /tmp/help.before /tmp/help.after
set -euo pipefail
bin=${1:?usage: help_pages.sh PBDVR_BINARY OUT_DIR}
out=${2:?usage: help_pages.sh PBDVR_BINARY OUT_DIR}
rm -rf "$out" && mkdir -p "$out"

# The subcommand names listed under "SUBCOMMANDS:" (or "Subcommands:") of a help page.
subcommands() {
  awk 'tolower($0) ~ /^subcommands:/ {on = 1; next}
       on && /^[^ ]/ {on = 0}
       on && /^  [a-z0-9]/ {print $1}'
}

visit() {  # visit NAME... : the page of `pbdvr NAME... --help`, then its subcommands
  local file="$out/pbdvr${*:+_}$(IFS=_; echo "$*").txt"
  "$bin" "$@" --help > "$file" 2>&1 || echo "exit status $?" >> "$file"
  local sub
  for sub in $(subcommands < "$file"); do visit "$@" "$sub"; done
}
visit
echo "$(ls "$out" | wc -l) help pages in $out"
