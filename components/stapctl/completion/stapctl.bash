# Bash completion for stapctl: commands and options, and the names of the live graph (components, services,
# topics) asked from the graph itself with `stapctl list` / `stapctl topics` (each takes about a second and a
# half of discovery). Installed to share/bash-completion/completions/stapctl of the stapctl package:
#   source install/stapctl/share/bash-completion/completions/stapctl

_stapctl_graph_option() {
  # --domain / --timeout already typed on the line apply to the graph queries too.
  local i
  for ((i = 1; i < ${#COMP_WORDS[@]} - 1; i++)); do
    case "${COMP_WORDS[i]}" in
      --domain) printf -- '--domain %s ' "${COMP_WORDS[i + 1]}" ;;
    esac
  done
}

_stapctl_components() {
  # shellcheck disable=SC2046
  stapctl $(_stapctl_graph_option) --timeout 2 list 2>/dev/null | awk 'NR > 1 { print $1 }'
}

_stapctl_topics() {
  # shellcheck disable=SC2046
  stapctl $(_stapctl_graph_option) --timeout 2 topics 2>/dev/null | awk '$1 ~ /^rt\/stap\// { sub(/^rt\/stap\//, "", $1); print $1 }'
}

_stapctl_services() {
  # shellcheck disable=SC2046
  stapctl $(_stapctl_graph_option) --timeout 2 topics 2>/dev/null |
    awk '$1 ~ /^rq\/stap\/.*Request$/ { s = $1; sub(/^rq\/stap\//, "", s); sub(/Request$/, "", s); print s }'
}

_stapctl_tasks() {
  local dir
  for dir in "${STAP_TASKS_DIR:-}" "$(dirname "$(command -v stapctl)")/../../stap_sim/share/stap_sim/tasks"; do
    if [ -n "$dir" ] && [ -d "$dir" ]; then
      find "$dir" -maxdepth 1 -name '*.yaml' -printf '%f\n' | sed 's/\.yaml$//'
      return
    fi
  done
}

_stapctl() {
  local cur prev command="" sub="" positional=0 i word
  cur="${COMP_WORDS[COMP_CWORD]}"
  prev="${COMP_WORDS[COMP_CWORD - 1]}"
  # The command, its subcommand and how many positional words follow them (options and their values skipped).
  for ((i = 1; i < COMP_CWORD; i++)); do
    word="${COMP_WORDS[i]}"
    case "$word" in
      --timeout | --domain | --count | --seed | --method | --preset | --budget | --render | --executive | --resend-after-restart | --component | --params) ((i++)) ;;
      -*) ;;
      *)
        if [ -z "$command" ]; then
          command="$word"
        elif [ -z "$sub" ] && { [ "$command" = param ] || [ "$command" = lifecycle ]; }; then
          sub="$word"
        else
          ((positional++))
        fi
        ;;
    esac
  done
  case "$prev" in
    --timeout | --domain | --count | --seed | --budget | --method | --preset | --executive | --resend-after-restart) return ;;
    --render) mapfile -t COMPREPLY < <(compgen -d -- "$cur"); return ;;
    --params) mapfile -t COMPREPLY < <(compgen -f -- "$cur"); return ;;
    --component) return ;;
  esac
  if [[ "$cur" == -* ]]; then
    local options="--timeout --domain --help --version"
    case "$command" in
      echo) options+=" --count" ;;
      topics) options+=" --component --params" ;;
      solve) options+=" --problem --goal --pddl-domain --max-depth --max-skeletons --seed --method --preset --budget --no-execute --open-loop --render --executive --resend-after-restart" ;;
    esac
    mapfile -t COMPREPLY < <(compgen -W "$options" -- "$cur")
    return
  fi
  local words=""
  case "$command" in
    "") words="list topics echo call param lifecycle solve" ;;
    echo) [ "$positional" -eq 0 ] && words="$(_stapctl_topics)" ;;
    call) [ "$positional" -eq 0 ] && words="$(_stapctl_services)" ;;
    param | lifecycle)
      if [ -z "$sub" ]; then
        words="get set"
      elif [ "$positional" -eq 0 ]; then
        words="$(_stapctl_components)"
      elif [ "$command" = lifecycle ] && [ "$sub" = set ] && [ "$positional" -eq 1 ]; then
        words="configure activate deactivate cleanup shutdown"
      fi
      ;;
    solve) [ "$positional" -eq 0 ] && words="$(_stapctl_tasks)" ;;
  esac
  mapfile -t COMPREPLY < <(compgen -W "$words" -- "$cur")
}

complete -F _stapctl stapctl
