#!/usr/bin/env bash
# Two hosts over a real link: two network namespaces joined by a veth pair whose addresses exist
# only inside them. The onboard namespace launches the onboard process of a bringup, the host
# namespace the operator's, each with the Cyclone configuration `delta launch --host` generates
# from deployment.hosts (that interface only, multicast off, the other host as unicast peer).
# Checks: the pose crosses onboard -> host and its echo host -> onboard at the source's 100 Hz;
# a 2 s cable pull is ridden through (the echo back at its rate after the link returns, found
# again within the 3 s lease); a host whose interface does not exist is refused naming both.
# Root only (namespaces): exits 77 (ctest: skipped) with a message otherwise.
# Usage: two_host_test.sh BIN_DIR DOMAIN_ID
set -u
BIN="$1"
DOMAIN="$2"
source "$(dirname "$0")/netns_pair.sh"

cat > "$WORK/two_hosts.yaml" <<YAML
deployment:
  domain_id: $DOMAIN
  hosts:
    onboard: {address: $A_OB, interface: $VOB}
    operator: {address: $A_HO, interface: $VHO}
processes:
  source:
    host: onboard
    required: true
    components: [{type: demo_pose_source, name: pose_source}]
    executors:
      main: {rate_hz: 100, mode: chain, members: [pose_source]}
  echo:
    host: operator
    components: [{type: demo_pose_echo, name: pose_echo}]
    executors:
      relay: {trigger: pose_echo.pose, members: [pose_echo]}
YAML
B="$WORK/two_hosts.yaml"

# The generated configurations, each checked inside its own namespace.
ip netns exec "$OB" "$BIN/delta" dds-config "$B" --host onboard > "$WORK/onboard.xml" || fail "dds-config onboard"
ip netns exec "$HO" "$BIN/delta" dds-config "$B" --host operator > "$WORK/operator.xml" || fail "dds-config operator"
grep -q "<NetworkInterface name=\"$VOB\"/>" "$WORK/onboard.xml" || fail "onboard config without its interface"
grep -q "<Peer address=\"$A_HO\"/>" "$WORK/onboard.xml" || fail "onboard config without the operator as peer"
grep -q "<AllowMulticast>false</AllowMulticast>" "$WORK/operator.xml" || fail "multicast not off"
# Outside its namespace the onboard interface does not exist: refused, naming host and interface.
out="$("$BIN/delta" dds-config "$B" --host onboard 2>&1)"; rc=$?
[ "$rc" -eq 2 ] && echo "$out" | grep -q "'$VOB' does not exist on this machine (host 'onboard')" ||
  fail "a missing interface was not refused by name (rc $rc: $out)"

ip netns exec "$OB" "$BIN/delta" launch "$B" --host onboard --duration 40 > "$WORK/onboard.log" 2>&1 &
PIDS+=($!)
ip netns exec "$HO" "$BIN/delta" launch "$B" --host operator --duration 40 > "$WORK/operator.log" 2>&1 &
PIDS+=($!)

# rate TOPIC NS CONFIG: the average rate over a 2 s window, seen in namespace NS.
rate() {
  ip netns exec "$2" "$BIN/delta" topic hz "$1" --window 2 --count 1 --domain "$DOMAIN" --dds-config "$3" 2>/dev/null |
    sed -n 's/.*average rate: \([0-9.]*\).*/\1/p' | head -1
}
within() { awk -v r="$1" -v lo="$2" -v hi="$3" 'BEGIN { exit !(r != "" && r >= lo && r <= hi) }'; }

sleep 4
r1="$(rate delta/demo/pose "$HO" "$WORK/operator.xml")"
within "$r1" 90 110 || fail "the pose did not cross onboard -> operator at 100 Hz (got '$r1')"
r2="$(rate delta/demo/echo "$OB" "$WORK/onboard.xml")"
within "$r2" 90 110 || fail "the echo did not cross operator -> onboard at 100 Hz (got '$r2')"
echo "across the link: pose $r1 Hz on the operator side, echo $r2 Hz back onboard"

# A 2 s cable pull: shorter than the 3 s lease, so nobody is lost; the echo comes back.
ip -n "$OB" link set "$VOB" down
sleep 2
ip -n "$OB" link set "$VOB" up
sleep 1
r3="$(rate delta/demo/echo "$OB" "$WORK/onboard.xml")"
within "$r3" 90 110 || fail "after a 2 s cable pull the echo is not back at 100 Hz (got '$r3')"
echo "after a 2 s cable pull: echo $r3 Hz"
grep -q "DDS: host 'onboard' on $VOB" "$WORK/onboard.log" || fail "the launcher did not say which configuration it used"

# Cross-host latency: the runtime's ping/pong components (typed writer -> executor -> reader)
# across the link, against ddsperf ping/pong over the same link and configurations.
LD=$((DOMAIN + 1))
ip netns exec "$HO" "$BIN/delta_host" --component bench_pong:pong --domain "$LD" --dds-config "$WORK/operator.xml" \
  --log-level warn > "$WORK/pong.log" 2>&1 &
PIDS+=($!)
ip netns exec "$OB" "$BIN/delta_host" --component bench_ping:ping --domain "$LD" --dds-config "$WORK/onboard.xml" \
  --log-level warn -p ping.samples:=3000 -p "ping.output_file:=$WORK/rtt.txt" > "$WORK/ping.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 1 300); do [ -s "$WORK/rtt.txt" ] && break; sleep 0.1; done
sleep 0.3
[ -s "$WORK/rtt.txt" ] || fail "the runtime's ping/pong across the link gave no round trips"
read -r n p50 p99 < <(python3 -c "
import sys
v = sorted(float(x) / 2e3 for x in open(sys.argv[1]).read().split())  # one-way, us
v = v[len(v) // 10:] if len(v) > 100 else v
print(len(v), v[len(v) // 2], v[int(0.99 * (len(v) - 1))])" "$WORK/rtt.txt")
[ "$n" -ge 1000 ] || fail "only $n round trips across the link"
CYCLONEDDS_URI="file://$WORK/operator.xml" ip netns exec "$HO" ddsperf -D 8 -i "$LD" pong > "$WORK/ddsperf_pong.log" 2>&1 &
PIDS+=($!)
CYCLONEDDS_URI="file://$WORK/onboard.xml" ip netns exec "$OB" ddsperf -Qminmatch:1 -Qinitwait:3 -D 5 -i "$LD" ping \
  > "$WORK/ddsperf_ping.log" 2>&1 || fail "ddsperf found no pong across the link"
read -r d50 d99 < <(sed -n 's/.* 50% \([0-9.]*\)us 90% [0-9.]*us 99% \([0-9.]*\)us.*/\1 \2/p' "$WORK/ddsperf_ping.log" |
  tail -n +2 | sort -n | awk '{a[NR]=$1; b[NR]=$2} END {m=int((NR+1)/2); print a[m], b[m]}')
printf 'cross-host one-way latency: runtime p50 %.1f us p99 %.1f us (%d round trips); ddsperf p50 %s us p99 %s us\n' \
  "$p50" "$p99" "$n" "$d50" "$d99"
awk -v a="$p50" 'BEGIN { exit !(a < 5000) }' || fail "runtime latency across the link p50 $p50 us"
echo "PASSED"
exit 0
