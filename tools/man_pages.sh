#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Writes the man pages of cellnet from its own help text, at build time: man_pages.sh CELLNET OUTDIR writes
# OUTDIR/cellnet.1 (`cellnet --help`) and OUTDIR/cellnet-VERB.1 for every verb (`cellnet VERB --help`), so the
# pages say exactly what the program says.
set -euo pipefail
program=$1
out=$2
mkdir -p "$out"
version=$("$program" --version)

# Help text as roff: verbatim lines; a leading '.' or "'" and every backslash escaped.
as_roff() { sed -e 's/\\/\\e/g' -e 's/^\([.'"'"']\)/\\\&\1/'; }

# page NAME TITLE SUMMARY SYNOPSIS HELP SEE_ALSO
page() {
  local name=$1 summary=$3 synopsis=$4 help=$5 see_also=$6
  {
    printf '.TH %s 1 "" "%s" "cellnet manual"\n' "$2" "$version"
    printf '.SH NAME\n%s \\- %s\n' "$name" "$(printf '%s' "$summary" | as_roff)"
    printf '.SH SYNOPSIS\n.nf\n%s\n.fi\n' "$(printf '%s' "$synopsis" | as_roff)"
    printf '.SH DESCRIPTION\n.nf\n%s\n.fi\n' "$(printf '%s\n' "$help" | as_roff)"
    printf '.SH EXIT STATUS\n0 success, 1 the input was refused, 2 usage error, 3 runtime fault, 4 a property required with --require does not hold, 5 no running cell of that name.\n'
    printf '.SH SEE ALSO\n%s\n' "$see_also"
  } >"$out/$name.1"
}

# The help names the program by the path it was run as; a page names it `cellnet`.
help_of() { local text; text=$("$program" "$@" --help); printf '%s\n' "${text//"$program"/cellnet}"; }

top=$(help_of)
# "  VERB   summary" lines under "Subcommands:".
listing=$(printf '%s\n' "$top" | awk '/^Subcommands:/ { listing = 1; next } listing && /^  [a-z]/ { print }')
see_also=""
while read -r verb summary; do
  see_also+="${see_also:+, }cellnet-$verb(1)"
done <<<"$listing"
page cellnet CELLNET "a supervisory controller for multi-robot work cells, programmed as Petri nets" \
  "cellnet VERB [OPTIONS] [ARGUMENTS]" "$top" "$see_also"
while read -r verb summary; do
  help=$(help_of "$verb")
  # awk reads the whole text: `grep -m1` would close the pipe early, and under pipefail printf's SIGPIPE
  # failed the build now and then.
  usage=$(printf '%s\n' "$help" | awk '!found && /^Usage:/ { sub(/^Usage: */, ""); print; found = 1 }')
  page "cellnet-$verb" "CELLNET-${verb^^}" "$summary" "$usage" "$help" "cellnet(1)"
done <<<"$listing"
