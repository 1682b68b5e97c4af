# Sourced by the scripts: `ensure_tools WHO TOOL...` installs, from Debian's packages, each
# TOOL that is not on the PATH; as root, or through sudo. A TOOL is installed by the package
# of the same name, or written TOOL=PKG[,PKG...] to name the packages that bring it (and what
# goes with it), e.g. mpicc=libopenmpi-dev,openmpi-bin,libclang-dev.
ensure_tools() {
    local who=$1
    shift
    local need=() spec tool pkgs p
    for spec in "$@"; do
        tool=${spec%%=*}
        if [ "$tool" = "$spec" ]; then
            pkgs=$tool
        else
            pkgs=${spec#*=}
        fi
        command -v "$tool" >/dev/null 2>&1 && continue
        for p in ${pkgs//,/ }; do
            [[ " ${need[*]} " == *" $p "* ]] || need+=("$p")
        done
    done
    if ((${#need[@]})); then
        echo "$who: installing ${need[*]}" >&2
        local sudo=()
        [ "$(id -u)" -eq 0 ] || sudo=(sudo)
        "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
        "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}"
    fi
}

# `ensure_files WHO FILE=PKG...` installs PKG when FILE does not exist (e.g. a font).
ensure_files() {
    local who=$1
    shift
    local spec
    for spec in "$@"; do
        [ -e "${spec%%=*}" ] && continue
        echo "$who: installing ${spec#*=} (for ${spec%%=*})" >&2
        local sudo=()
        [ "$(id -u)" -eq 0 ] || sudo=(sudo)
        "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
        "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${spec#*=}"
    done
}
