# Sourced by scripts/setup.sh and scripts/check_viewers.sh:
#   install_missing WHO PACKAGE...
# installs (apt-get, as root) the Debian packages not installed yet.
install_missing() {
  local who=$1 missing="" p
  shift
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
  done
  if [ -n "$missing" ]; then
    echo "$who: installing$missing"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    # shellcheck disable=SC2086
    apt-get install -y -qq --no-install-recommends $missing
  fi
}
