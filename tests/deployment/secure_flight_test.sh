#!/usr/bin/env bash
# DDS Security on loopback (no root needed): `delta security init` for bringup/sil_flight.yaml
# with both hosts on lo, the onboard stack launched with the onboard identity (its launcher with
# the launcher identity), the operator commanding with the operator identity. The operator arms,
# takes off and hovers; a participant without security and one whose certificate another CA
# signed see nothing and cannot command (the robot keeps hovering); the onboard identity is
# refused the mode-request writer in words; the operator lands, the board is disarmed. Then the
# overhead: one-way latency of the runtime's ping/pong (operator ping, onboard pong) and the time
# to the first sample of a fresh participant, with and without security.
#   secure_flight_test.sh BIN_DIR SOURCE_DIR DOMAIN
set -u
BIN=$1 SRC=$2 DOMAIN=$3
WORK=$(mktemp -d /tmp/delta_secure.XXXXXX)
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done
  sleep 0.5
  for p in "${PIDS[@]}"; do kill -9 "$p" 2>/dev/null; done
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  [ -f "$WORK/onboard.log" ] && grep -v "info: t=" "$WORK/onboard.log" | tail -20 >&2
  exit 1
}
export DELTA_BIN_DIR="$BIN"
LINK="/tmp/delta_spinal_secure_$$"
secure_bringup() {  # OUT SECURITY_DIR DOMAIN
  sed -e "s|onboard: {address: 127.0.0.1}|onboard: {address: 127.0.0.1, interface: lo}|" \
      -e "s|ground: {address: 127.0.0.1}|ground: {address: 127.0.0.1, interface: lo}|" \
      -e "s|^deployment:|deployment:\n  domain_id: $3\n  security: $2|" \
      -e "s|/tmp/delta_spinal_flight|$LINK|g" "$SRC/bringup/sil_flight.yaml" > "$1"
  grep -q "interface: lo" "$1" && grep -q "security: $2" "$1" || fail "bringup/sil_flight.yaml no longer has the lines this test edits"
}
B="$WORK/robot.yaml"
secure_bringup "$B" "$WORK/keys" "$DOMAIN"
"$BIN/delta" security init "$WORK/keys" --bringup "$B" > "$WORK/init.log" || fail "security init"
grep -q "host 'ground' presents the operator identity" "$WORK/init.log" || fail "the ground host is not the operator"
"$BIN/delta" dds-config "$B" --host ground > "$WORK/operator.xml" || fail "dds-config ground"
"$BIN/delta" dds-config "$B" --host onboard > "$WORK/onboard.xml" || fail "dds-config onboard"
grep -q "operator_cert.pem" "$WORK/operator.xml" && grep -q "onboard_cert.pem" "$WORK/onboard.xml" ||
  fail "the host configurations do not carry their identities"
# A rogue deployment: its own CA, the same names; its operator trusts only its own CA.
secure_bringup "$WORK/rogue.yaml" "$WORK/rogue_keys" "$DOMAIN"
"$BIN/delta" security init "$WORK/rogue_keys" --bringup "$WORK/rogue.yaml" > /dev/null || fail "rogue init"
"$BIN/delta" dds-config "$WORK/rogue.yaml" --host ground > "$WORK/rogue.xml" || fail "dds-config rogue"
# Plain: the same loopback configuration without the Security element.
sed '/<Security>/,/<\/Security>/d' "$WORK/operator.xml" > "$WORK/plain.xml"
grep -q "<Security>" "$WORK/plain.xml" && fail "could not strip the Security element"

OP=(--domain "$DOMAIN" --dds-config "$WORK/operator.xml")
state() {  # CONFIG...: the flight state in one mode state sample ("" when none in 3 s)
  "$BIN/delta" topic echo delta/mode/state --count 1 --timeout 3 --domain "$DOMAIN" "$@" 2>/dev/null |
    sed -n 's/^flight_state: \(FS_[A-Z_]*\).*/\1/p' | head -1
}
wait_state() {  # WANT TIMEOUT_S
  local t0=$SECONDS
  while [ $((SECONDS - t0)) -lt "$2" ]; do
    [ "$(state --dds-config "$WORK/operator.xml")" = "$1" ] && return 0
    sleep 0.5
  done
  return 1
}

"$BIN/delta" launch "$B" --host onboard --duration 120 > "$WORK/onboard.log" 2>&1 &
PIDS+=($!)
wait_state FS_ARM_OFF 40 || fail "the operator never saw the secure robot's mode state"
grep -q "delta-dds-onboard-launcher" "$WORK/onboard.log" || fail "the launcher did not use the launcher identity"
armed=0
for _ in $(seq 1 20); do
  "$BIN/delta" cmd arm "${OP[@]}" >> "$WORK/cmd.log" 2>&1 && { armed=1; break; }
  sleep 1
done
[ "$armed" -eq 1 ] || fail "the operator's arm was refused for 20 s: $(tail -3 "$WORK/cmd.log")"
wait_state FS_ARM_ON 10 || fail "not ARM_ON 10 s after the operator's arm"
"$BIN/delta" cmd takeoff "${OP[@]}" >> "$WORK/cmd.log" 2>&1 || fail "the operator's takeoff was refused"
wait_state FS_HOVER 30 || fail "not hovering 30 s after the operator's takeoff"
echo "secure: the operator armed, took off, hovering"

# No security at all: no data, no command.
[ -z "$(state --dds-config "$WORK/plain.xml")" ] || fail "a participant without security read the mode state"
"$BIN/delta" cmd land --domain "$DOMAIN" --dds-config "$WORK/plain.xml" --timeout 3 > "$WORK/plain_cmd.log" 2>&1 &&
  fail "a participant without security commanded a landing"
grep -q "no mode supervisor" "$WORK/plain_cmd.log" || fail "unexpected answer without security: $(cat "$WORK/plain_cmd.log")"
# A certificate of another CA: the handshake fails, no data, no command.
[ -z "$(state --dds-config "$WORK/rogue.xml")" ] || fail "a rogue identity read the mode state"
"$BIN/delta" cmd land --domain "$DOMAIN" --dds-config "$WORK/rogue.xml" --timeout 3 > "$WORK/rogue_cmd.log" 2>&1 &&
  fail "a rogue identity commanded a landing"
grep -q "no mode supervisor" "$WORK/rogue_cmd.log" || fail "unexpected answer to a rogue identity: $(cat "$WORK/rogue_cmd.log")"
# A valid identity without the grant: the writer is refused, in words.
"$BIN/delta" cmd land --domain "$DOMAIN" --dds-config "$WORK/onboard.xml" --timeout 3 > "$WORK/onboard_cmd.log" 2>&1 &&
  fail "the onboard identity commanded a landing"
grep -q "creating writer on 'delta/mode/command': refused by DDS Security" "$WORK/onboard_cmd.log" ||
  fail "the onboard identity's refusal is not said in words: $(cat "$WORK/onboard_cmd.log")"
[ "$(state --dds-config "$WORK/operator.xml")" = FS_HOVER ] || fail "the mission was disturbed by the refused participants"
echo "refused: no security ($(tail -1 "$WORK/plain_cmd.log")), rogue CA, onboard identity ($(grep -o "refused by DDS Security[^(]*" "$WORK/onboard_cmd.log"))"

"$BIN/delta" cmd land "${OP[@]}" >> "$WORK/cmd.log" 2>&1 || fail "the operator's land was refused"
wait_state FS_ARM_OFF 30 || fail "not disarmed 30 s after the operator's land"
"$BIN/delta" topic echo delta/spinal/status --count 1 --timeout 3 "${OP[@]}" > "$WORK/status.txt" 2>/dev/null
grep -q "armed: false" "$WORK/status.txt" || fail "the board is not reported disarmed: $(head -20 "$WORK/status.txt")"
echo "secure: landed, board disarmed"

# Overhead (the governance covers the bringup's domain only: a partition of its own there): latency of the runtime's ping (operator) / pong (onboard), and the time
# a fresh participant needs for its first sample of a 100 Hz publisher (discovery and, secure,
# the authentication handshake).
LD="$DOMAIN --partition overhead"
latency() {  # PING_XML PONG_XML -> "p50 p99" one-way us
  rm -f "$WORK/rtt.txt"
  "$BIN/delta_host" --component bench_pong:pong --domain $LD --dds-config "$2" --log-level warn > "$WORK/pong.log" 2>&1 &
  local pong=$!
  "$BIN/delta_host" --component bench_ping:ping --domain $LD --dds-config "$1" --log-level warn \
    -p ping.samples:=3000 -p "ping.output_file:=$WORK/rtt.txt" > "$WORK/ping.log" 2>&1 &
  local ping=$!
  for _ in $(seq 1 300); do [ -s "$WORK/rtt.txt" ] && break; sleep 0.1; done
  sleep 0.3
  kill "$ping" "$pong" 2>/dev/null
  wait "$ping" "$pong" 2>/dev/null
  [ -s "$WORK/rtt.txt" ] || fail "no round trips ($(tail -3 "$WORK/ping.log"))"
  python3 -c "
import sys
v = sorted(float(x) / 2e3 for x in open(sys.argv[1]).read().split())
v = v[len(v) // 10:]
print('%.1f %.1f' % (v[len(v) // 2], v[int(0.99 * (len(v) - 1))]))" "$WORK/rtt.txt"
}
first_sample() {  # SOURCE_XML READER_XML -> median seconds to the first sample over 3 fresh readers
  "$BIN/delta_host" --component demo_pose_source:source --domain $LD --dds-config "$1" --log-level warn > /dev/null 2>&1 &
  local src=$!
  sleep 2
  local times=()
  for _ in 1 2 3; do
    local t0 t1
    t0=$(date +%s.%N)
    "$BIN/delta" topic echo delta/demo/pose --count 1 --timeout 10 --domain $LD --dds-config "$2" > /dev/null 2>&1 ||
      fail "no first sample"
    t1=$(date +%s.%N)
    times+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.4f", b - a }')")
  done
  kill "$src"
  wait "$src" 2>/dev/null
  printf '%s\n' "${times[@]}" | sort -n | sed -n 2p
}
sed '/<Security>/,/<\/Security>/d' "$WORK/onboard.xml" > "$WORK/plain_onboard.xml"
read -r pp50 pp99 < <(latency "$WORK/plain.xml" "$WORK/plain_onboard.xml")
read -r sp50 sp99 < <(latency "$WORK/operator.xml" "$WORK/onboard.xml")
pd=$(first_sample "$WORK/plain_onboard.xml" "$WORK/plain.xml")
sd=$(first_sample "$WORK/onboard.xml" "$WORK/operator.xml")
[ -n "$pp50" ] && [ -n "$sp50" ] && [ -n "$pd" ] && [ -n "$sd" ] || fail "an overhead measurement failed (see above)"
printf 'one-way latency (runtime ping/pong, 3000 round trips): plain p50 %s us p99 %s us; secure p50 %s us p99 %s us (x%.2f at p50)\n' \
  "$pp50" "$pp99" "$sp50" "$sp99" "$(awk -v a="$sp50" -v b="$pp50" 'BEGIN { print a / b }')"
printf 'first sample of a fresh participant (median of 3): plain %.3f s, secure %.3f s (x%.2f)\n' "$pd" "$sd" \
  "$(awk -v a="$sd" -v b="$pd" 'BEGIN { print a / b }')"
awk -v a="$sp50" 'BEGIN { exit !(a < 5000) }' || fail "secure latency p50 $sp50 us"
echo "PASS"
