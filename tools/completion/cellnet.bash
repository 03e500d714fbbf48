# Bash completion for cellnet: the verbs, each verb's flags (read from its own --help, so they never drift from
# the program), and the names of the cells running on this machine (their control sockets in /dev/shm) where a
# verb takes a CELL. Installed as share/bash-completion/completions/cellnet; or `source` it from ~/.bashrc.

# The cells of this machine, one a line: CELL, or CELL.CONTROLLER for one controller of a split cell.
_cellnet_cells() {
  local socket name
  for socket in /dev/shm/cellnet.*.sock; do
    [[ -S $socket ]] || continue
    name=${socket#/dev/shm/cellnet.}
    printf '%s\n' "${name%.sock}"
  done
}

_cellnet() {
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
      local i positionals=0
      for ((i = 2; i < COMP_CWORD; i++)); do
        [[ ${COMP_WORDS[i]} == -* ]] || ((positionals++))
      done
      if ((positionals == 0)); then
        COMPREPLY=($(compgen -W "$(_cellnet_cells)" -- "$cur"))
        return
      fi
      ;;
  esac
  COMPREPLY=($(compgen -f -- "$cur"))
}

complete -o filenames -o bashdefault -F _cellnet cellnet
