# Sourced by the scripts: `ensure_tools WHO TOOL...` installs, from Debian's packages, each
# TOOL (its package has the same name) that is not on the PATH; as root, or through sudo.
ensure_tools() {
    local who=$1
    shift
    local need=() t
    for t in "$@"; do
        command -v "$t" >/dev/null 2>&1 || need+=("$t")
    done
    if ((${#need[@]})); then
        echo "$who: installing ${need[*]}" >&2
        local sudo=()
        [ "$(id -u)" -eq 0 ] || sudo=(sudo)
        "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
        "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}"
    fi
}
