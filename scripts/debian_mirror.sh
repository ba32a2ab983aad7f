#!/usr/bin/env bash
# Print the URI of the Debian archive that this machine's apt sources use for the suite bookworm
# (the mirror scripts/setup.sh adds bookworm-backports from); exit 1, printing nothing, when no
# enabled source serves it. Reads the deb822 files (sources.list.d/*.sources, Debian 12's
# default) first, then the one-line lists (sources.list, sources.list.d/*.list); only http(s)
# URIs count. APT_DIR (first argument, default /etc/apt) is where the sources are read from.
set -euo pipefail
APT_DIR=${1:-/etc/apt}

from_deb822() {
  # stanzas are separated by blank lines; continuation lines (leading space) fold into the field
  awk 'BEGIN { RS = ""; FS = "\n" }
       {
         types = ""; uris = ""; suites = ""; enabled = "yes"; field = ""
         for (i = 1; i <= NF; i++) {
           line = $i
           if (line ~ /^#/) continue
           if (line ~ /^[ \t]/) { value[field] = value[field] " " line; continue }
           split(line, kv, ":"); field = tolower(kv[1]); sub(/^[^:]*:[ \t]*/, "", line); value[field] = line
         }
         types = " " value["types"] " "; uris = value["uris"]; suites = " " value["suites"] " "
         if ("enabled" in value) enabled = tolower(value["enabled"])
         gsub(/[ \t]+/, " ", suites); gsub(/[ \t]+/, " ", types)
         if (enabled != "no" && types ~ / deb / && suites ~ / bookworm /) {
           n = split(uris, u, /[ \t]+/)
           for (j = 1; j <= n; j++) if (u[j] ~ /^https?:\/\//) { print u[j]; exit }
         }
         delete value
       }' "$@"
}

from_one_line() {
  # deb [options] URI SUITE COMPONENTS...
  awk '$1 == "deb" {
         line = $0; sub(/^deb[ \t]+/, "", line); sub(/^\[[^]]*\][ \t]*/, "", line)
         n = split(line, f, /[ \t]+/)
         if (n >= 2 && f[2] == "bookworm" && f[1] ~ /^https?:\/\//) { print f[1]; exit }
       }' "$@"
}

uri=""
shopt -s nullglob
sources=("$APT_DIR"/sources.list.d/*.sources)
lists=()
[ -f "$APT_DIR/sources.list" ] && lists+=("$APT_DIR/sources.list")
lists+=("$APT_DIR"/sources.list.d/*.list)
[ ${#sources[@]} -gt 0 ] && uri=$(from_deb822 "${sources[@]}")
[ -z "$uri" ] && [ ${#lists[@]} -gt 0 ] && uri=$(from_one_line "${lists[@]}")
[ -n "$uri" ] || exit 1
echo "${uri%/}"
