# SPDX-License-Identifier: Apache-2.0
# Bash completion for cellnet: the verbs, each verb's flags (read from its own --help, so they never drift from
# the program), the names of the cells running on this machine (their control sockets in /dev/shm) where a
# verb takes a CELL, and the transitions, places and signals of that cell's net file (why, choose, signal,
# trace --break/--place). Installed as share/bash-completion/completions/cellnet; or `source` it from
# ~/.bashrc. zsh runs it too, through bashcompinit (tools/completion/_cellnet).

# The cells of this machine, one a line: CELL, or CELL.CONTROLLER for one controller of a split cell.
_cellnet_cells() {
  local socket name
  for socket in /dev/shm/cellnet.*.sock; do
    [[ -S $socket ]] || continue
    name=${socket#/dev/shm/cellnet.}
    printf '%s\n' "${name%.sock}"
  done
}

# The net file the running cell $2 runs, as a path this shell can open: its status names it as the cell was
# given it, so a relative one is taken from the cell's working directory.
_cellnet_net_file() {
  local program=$1 cell=$2 file pid
  file=$("$program" status "$cell" --json 2>/dev/null | grep -o '"net":{"file":"[^"]*"' | head -n 1)
  file=${file#*\"file\":\"}
  file=${file%\"}
  [[ -n $file ]] || return 0
  if [[ $file != /* ]]; then
    pid=$("$program" list --json 2>/dev/null | grep -o "\"name\":\"$cell\"[^{}]*\"pid\":[0-9]*" | grep -o '[0-9]*$')
    [[ -n $pid ]] || return 0
    file=/proc/$pid/cwd/$file
  fi
  printf '%s\n' "$file"
}

# The transitions, places or signals (WHAT) of net file $2, one a line, read from its expanded YAML (so a
# subnet's names are there too): the ids of `transitions:` or `places:`, or the gates of the transitions.
_cellnet_net_names() {
  local program=$1 file=$2 what=$3
  [[ -n $file ]] || return 0
  "$program" export "$file" --to yaml 2>/dev/null | awk -v what="$what" '
    /^[a-z_]+:/ { section = substr($1, 1, length($1) - 1); next }
    what != "signals" && section == what && match($0, /^  - \{?id: [^,}]+/) {
      id = substr($0, RSTART, RLENGTH); sub(/^  - \{?id: /, "", id); print id
    }
    what == "signals" && section == "transitions" {
      line = $0
      while (match(line, /(permissive|inhibitive): \[[^]]*\]/)) {
        list = substr(line, RSTART, RLENGTH); line = substr(line, RSTART + RLENGTH)
        sub(/^[a-z]+: \[/, "", list); sub(/\]$/, "", list)
        n = split(list, gates, /, */)
        for (i = 1; i <= n; i++) if (gates[i] !~ /^place:/ && gates[i] != "") print gates[i]
      }
    }' | sort -u
}

_cellnet() {
  # Under zsh (bashcompinit) arrays count from 0 as in bash, and a glob that matches nothing is dropped.
  [[ -n ${ZSH_VERSION-} ]] && setopt localoptions ksharrays nullglob
  local cur=${COMP_WORDS[COMP_CWORD]}
  local prev=${COMP_WORDS[COMP_CWORD - 1]}
  local program=${COMP_WORDS[0]}
  local IFS=$'\n'
  COMPREPLY=()
  if ((COMP_CWORD == 1)); then
    if [[ $cur == -* ]]; then
      COMPREPLY=($(compgen -W $'--help\n--version' -- "$cur"))
    else
      COMPREPLY=($(compgen -W "$("$program" --help 2>/dev/null |
        awk '/^Subcommands:/ { listing = 1; next } listing && /^  [a-z]/ { print $1 }')" -- "$cur"))
    fi
    return
  fi
  local verb=${COMP_WORDS[1]}
  if [[ $cur == -* ]]; then
    COMPREPLY=($(compgen -W "$("$program" "$verb" --help 2>/dev/null |
      grep -oE '(^|[ ,])--?[A-Za-z][A-Za-z0-9-]*' | tr -d ' ,' | sort -u)" -- "$cur"))
    return
  fi
  if [[ $prev == --cell ]]; then
    COMPREPLY=($(compgen -W "$(_cellnet_cells)" -- "$cur"))
    return
  fi
  case $verb in
    status | signal | ack | why | reload | trace | stop | choose | teach | web)
      # The first word after the verb that is not an option names the cell.
      local i positionals=0 cell=
      for ((i = 2; i < COMP_CWORD; i++)); do
        [[ ${COMP_WORDS[i]} == -* ]] && continue
        [[ ${COMP_WORDS[i - 1]} == --break || ${COMP_WORDS[i - 1]} == --place || ${COMP_WORDS[i - 1]} == --device ]] &&
          continue
        ((positionals++ == 0)) && cell=${COMP_WORDS[i]}
      done
      if ((positionals == 0)) && [[ $prev != --break && $prev != --place ]]; then
        COMPREPLY=($(compgen -W "$(_cellnet_cells)" -- "$cur"))
        return
      fi
      # The running cell's names: a transition for why, choose and --break, a place for --place, a signal for
      # signal's NAME=VALUE (offered as NAME=).
      local what=
      if [[ $verb == trace && $prev == --break ]]; then
        what=transitions
      elif [[ $verb == trace && $prev == --place ]]; then
        what=places
      elif ((positionals == 1)); then
        case $verb in
          why | choose) what=transitions ;;
          signal) what=signals ;;
        esac
      fi
      if [[ -n $what && -n $cell ]]; then
        local names
        names=$(_cellnet_net_names "$program" "$(_cellnet_net_file "$program" "$cell")" "$what")
        [[ $what == signals ]] && names=$(printf '%s\n' "$names" | sed '/^$/d; s/$/=/')
        COMPREPLY=($(compgen -W "$names" -- "$cur"))
        return
      fi
      ;;
  esac
  COMPREPLY=($(compgen -f -- "$cur"))
}

complete -o filenames -o bashdefault -F _cellnet cellnet
