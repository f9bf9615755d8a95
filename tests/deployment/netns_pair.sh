# Sourced by the two-host tests: two network namespaces joined by a veth pair whose addresses
# exist only inside them, deleted (with every process in PIDS) on exit. Root only: exits 77
# (ctest: skipped) with a message otherwise. Sets OB HO (namespaces), VOB VHO (interfaces),
# A_OB A_HO (addresses), WORK (a scratch folder), and fail() (prints the logs of WORK, exits 1).
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIPPED: the two-host tests need root (network namespaces and a veth pair)"
  exit 77
fi
TAG="d$$"
OB="${TAG}ob"; HO="${TAG}ho"                   # namespace names
VOB="${TAG}vo"; VHO="${TAG}vh"                 # interface names (<= 15 characters)
NET="10.$((200 + $$ % 50)).$(( ($$ / 50) % 250 ))"
A_OB="$NET.1"; A_HO="$NET.2"
WORK="$(mktemp -d /tmp/delta_twohost.XXXXXX)"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for _ in $(seq 1 50); do
    alive=0
    for p in "${PIDS[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ "$alive" -eq 0 ] && break
    sleep 0.2
  done
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done
  ip netns del "$OB" 2>/dev/null
  ip netns del "$HO" 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
# Cyclone's per-packet send errors while a cable is pulled are expected: filtered from the logs.
fail() {
  echo "FAIL: $*"
  for f in "$WORK"/*.log; do echo "--- $f"; grep -v "ddsi_udp_conn_write" "$f" | tail -25; done
  exit 1
}
if ! ip netns add "$OB" 2>"$WORK/netns.err"; then
  echo "SKIPPED: ip netns add failed: $(cat "$WORK/netns.err")"
  exit 77
fi
ip netns add "$HO" || fail "ip netns add $HO"
if ! ip link add "$VOB" type veth peer name "$VHO" 2>"$WORK/veth.err"; then
  echo "SKIPPED: ip link add ... type veth failed: $(cat "$WORK/veth.err")"
  exit 77
fi
ip link set "$VOB" netns "$OB" && ip link set "$VHO" netns "$HO" || fail "moving the veth ends"
ip -n "$OB" addr add "$A_OB/24" dev "$VOB" && ip -n "$HO" addr add "$A_HO/24" dev "$VHO" || fail "addresses"
for ns in "$OB" "$HO"; do ip -n "$ns" link set lo up; done
ip -n "$OB" link set "$VOB" up && ip -n "$HO" link set "$VHO" up || fail "links up"
