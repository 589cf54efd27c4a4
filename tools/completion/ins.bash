# bash completion for ins, ecsim and insmon (installed as
# share/bash-completion/completions/{ins,ecsim,insmon}; or: source this file)

_ins_sim_complete()
{
    local cur prev opts
    cur=${COMP_WORDS[COMP_CWORD]}
    prev=${COMP_WORDS[COMP_CWORD-1]}
    case ${COMP_WORDS[0]##*/} in
    ins)
        opts="--sea-state --params --gmt --virtual-time --duration --trace --trace-every
              --trace-exact --link --nmea --pcap --rt-priority --ignore-bit --quiet --headless
              --script --script-lenient --dx-dir --ec-test --junit --ec-wait --ec-period
              --control --control-any-address --lockstep -h --help --version"
        case $prev in
        --sea-state) COMPREPLY=($(compgen -W "1 2 3 4 5 6 7" -- "$cur")); return ;;
        --link) COMPREPLY=($(compgen -W "pty: fifo: none" -- "$cur")); compopt -o nospace; return ;;
        --nmea) COMPREPLY=($(compgen -W "pty: udp:" -- "$cur")); compopt -o nospace; return ;;
        --control) COMPREPLY=($(compgen -W "unix: tcp:127.0.0.1:" -- "$cur")); compopt -o nospace; return ;;
        --ec-test) COMPREPLY=($(compgen -W "list all" -- "$cur")); return ;;
        --dx-dir) COMPREPLY=($(compgen -d -- "$cur")); return ;;
        --params|--trace|--pcap|--script|--junit) COMPREPLY=($(compgen -f -- "$cur")); return ;;
        --gmt|--duration|--trace-every|--rt-priority|--ec-wait|--ec-period) return ;;
        esac ;;
    ecsim)
        opts="--link --select --duration --stay --connect-timeout --quiet --summary --fault
              --t-resp -h --help --version"
        case $prev in
        --link) COMPREPLY=($(compgen -W "pty: fifo:" -- "$cur")); compopt -o nospace; return ;;
        --select) COMPREPLY=($(compgen -W "att nav both none" -- "$cur")); return ;;
        --summary) COMPREPLY=($(compgen -f -- "$cur")); return ;;
        --duration|--connect-timeout|--fault|--t-resp) return ;;
        esac ;;
    insmon)
        opts="--ins --ec --log --pcap --duration --stay --connect-timeout -h --help --version"
        case $prev in
        --ins|--ec|--log|--pcap) COMPREPLY=($(compgen -f -- "$cur")); return ;;
        --duration|--connect-timeout) return ;;
        esac ;;
    *) return ;;
    esac
    COMPREPLY=($(compgen -W "$opts" -- "$cur"))
}
complete -F _ins_sim_complete ins ecsim insmon
