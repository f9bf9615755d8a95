#!/usr/bin/env bash
# A flight across the link: the SIL twin and the onboard stack (bringup/sil_flight.yaml) in the
# onboard namespace, the operator in the host namespace (`delta cmd`, the joystick client reading
# a pad stream from a FIFO with the dead-man held). The operator arms and takes off across the
# link and takes teleop control in hover; 5 % packet loss for 6 s keeps it hovering; then the
# cable is pulled for 13 s: the robot side lands
# on the teleop failsafe (0.5 s of teleop silence while it had control) and disarms, the host side
# loses the robot (no mode state within the 3 s lease), and both find each other again after
# the link returns. Then on the ground: the operator arms and stands the robot up across the link
# and rolls it with the pad's stick; a second 13 s pull stops the roll on the teleop failsafe
# (0.5 s of teleop silence while the sticks rolled it) and the robot stays standing until the
# link returns. Root only: exits 77 (ctest: skipped) with a message otherwise.
# Usage: two_host_flight_test.sh BIN_DIR SOURCE_DIR DOMAIN_ID
set -u
BIN="$1"
SRC="$2"
DOMAIN="$3"
source "$(dirname "$0")/netns_pair.sh"

LINK="/tmp/delta_spinal_twohost_$$"
# bringup/sil_flight.yaml on this link: the hosts' interfaces, a domain and a serial link of its own.
sed -e "s|onboard: {address: 127.0.0.1}|onboard: {address: $A_OB, interface: $VOB}|" \
    -e "s|ground: {address: 127.0.0.1}|ground: {address: $A_HO, interface: $VHO}|" \
    -e "s|^deployment:|deployment:\n  domain_id: $DOMAIN|" \
    -e "s|/tmp/delta_spinal_flight|$LINK|g" "$SRC/bringup/sil_flight.yaml" > "$WORK/robot.yaml"
grep -q "interface: $VOB" "$WORK/robot.yaml" && grep -q "$LINK" "$WORK/robot.yaml" ||
  fail "bringup/sil_flight.yaml no longer has the lines this test edits"
B="$WORK/robot.yaml"
ip netns exec "$HO" "$BIN/delta" dds-config "$B" --host ground > "$WORK/ground.xml" || fail "dds-config ground"
OPS=(--domain "$DOMAIN" --dds-config "$WORK/ground.xml")
# state NS CONFIG: the flight state in one mode state sample seen in namespace NS ("" when none in 2 s).
state() {
  ip netns exec "$1" "$BIN/delta" topic echo delta/mode/state --count 1 --timeout 2 --domain "$DOMAIN" \
    --dds-config "$2" 2>/dev/null | sed -n 's/^flight_state: \(FS_[A-Z_]*\).*/\1/p' | head -1
}
wait_state() {  # NS CONFIG WANT TIMEOUT_S
  local t0=$SECONDS
  while [ $((SECONDS - t0)) -lt "$4" ]; do
    [ "$(state "$1" "$2")" = "$3" ] && return 0
    sleep 0.5
  done
  return 1
}
gmode() {  # NS CONFIG: the ground mode in one mode state sample ("" when none in 2 s)
  ip netns exec "$1" "$BIN/delta" topic echo delta/mode/state --count 1 --timeout 2 --domain "$DOMAIN" \
    --dds-config "$2" 2>/dev/null | sed -n 's/^ground_mode: \(GM_[A-Z_]*\).*/\1/p' | head -1
}
wait_gmode() {  # NS CONFIG WANT TIMEOUT_S
  local t0=$SECONDS
  while [ $((SECONDS - t0)) -lt "$4" ]; do
    [ "$(gmode "$1" "$2")" = "$3" ] && return 0
    sleep 0.5
  done
  return 1
}

ip netns exec "$OB" "$BIN/delta" launch "$B" --host onboard --duration 160 > "$WORK/onboard.log" 2>&1 &
PIDS+=($!)
ip netns exec "$OB" "$BIN/delta" dds-config "$B" --host onboard > "$WORK/onboard.xml" || fail "dds-config onboard"
wait_state "$HO" "$WORK/ground.xml" FS_ARM_OFF 30 || fail "the host side never saw the robot's mode state"
# The operator side records the whole mission across the link (stopped with SIGINT at the end).
ip netns exec "$HO" "$BIN/delta" record --all "${OPS[@]}" -o "$WORK/host.mcap" > "$WORK/record.log" 2>&1 &
REC_PID=$!
PIDS+=($REC_PID)

# The pad: a FIFO held open by its writer, the kernel layout's INIT burst, then L1 (the dead-man);
# the left stick is pushed forward while the file $WORK/stick exists (the ground phase).
mkfifo "$WORK/pad"
exec 7<>"$WORK/pad"  # a writer from the start: the client never reads an EOF (an unplugged pad)
python3 - "$WORK/pad" "$WORK/stick" > /dev/null 2>&1 <<'PY' &
import os, struct, sys, time
with open(sys.argv[1], "wb", buffering=0) as f:
    ev = lambda t, v, typ, n: struct.pack("<IhBB", t, v, typ, n)
    burst = b"".join(ev(0, 0, 0x81, b) for b in range(13)) + b"".join(
        ev(0, -32767 if a in (2, 5) else 0, 0x82, a) for a in range(8))
    f.write(burst)
    time.sleep(1.0)
    f.write(ev(1000, 1, 0x01, 4))  # L1 pressed, held from here on
    pushed, t = False, 2000
    for _ in range(3600):  # 180 s
        want = os.path.exists(sys.argv[2])
        if want != pushed:
            f.write(ev(t, -19000 if want else 0, 0x02, 1))  # left stick Y: up (forward) is negative raw
            pushed = want
        t += 50
        time.sleep(0.05)
PY
PIDS+=($!)
ip netns exec "$HO" "$BIN/delta" teleop --device "$WORK/pad" --layout ps4_kernel --duration 150 "${OPS[@]}" \
  > "$WORK/teleop.log" 2>&1 &
PIDS+=($!)

# Armed once the estimator has its first mocap fixes (the pre-arm check refuses before).
armed=0
for _ in $(seq 1 20); do
  ip netns exec "$HO" "$BIN/delta" cmd arm "${OPS[@]}" >> "$WORK/cmd.log" 2>&1 && { armed=1; break; }
  sleep 1
done
[ "$armed" -eq 1 ] || fail "arm across the link refused for 20 s"
wait_state "$HO" "$WORK/ground.xml" FS_ARM_ON 10 || fail "not ARM_ON 10 s after the arm across the link"
ip netns exec "$HO" "$BIN/delta" cmd takeoff "${OPS[@]}" >> "$WORK/cmd.log" 2>&1 || fail "takeoff across the link refused"
wait_state "$HO" "$WORK/ground.xml" FS_HOVER 30 || fail "not hovering 30 s after the take-off across the link"
sleep 2
echo "armed, took off and hovering across the link, the teleop client holding the dead-man"

# 5 % packet loss on both ends for 6 s: netem where the kernel has it, else nftables (this
# kernel has no netem); the robot keeps hovering, the teleop failsafe does not trip.
if ip netns exec "$OB" tc qdisc add dev "$VOB" root netem loss 5% 2>"$WORK/netem.err"; then
  ip netns exec "$HO" tc qdisc add dev "$VHO" root netem loss 5%
  loss="netem"
elif command -v nft > /dev/null; then
  for ns in "$OB" "$HO"; do
    ip netns exec "$ns" nft add table inet lossy
    ip netns exec "$ns" nft add chain inet lossy out '{ type filter hook output priority 0; }'
    ip netns exec "$ns" nft add rule inet lossy out meta l4proto udp numgen random mod 100 '<' 5 counter drop
  done
  loss="nftables; netem: $(sed 's/^Error: //' "$WORK/netem.err" | head -1)"
else
  loss=""
  echo "SKIPPED (that case only): no netem ($(cat "$WORK/netem.err")) and no nft for packet loss"
fi
if [ -n "$loss" ]; then
  sleep 6
  dropped="$(ip netns exec "$OB" nft list ruleset 2>/dev/null | sed -n 's/.*counter packets \([0-9]*\).*/\1/p' | head -1)"
  [ "$(state "$HO" "$WORK/ground.xml")" = FS_HOVER ] || fail "not hovering after 6 s of 5 % packet loss ($loss)"
  ! grep -q "teleop lost" "$WORK/onboard.log" || fail "the teleop failsafe tripped under 5 % packet loss"
  for ns in "$OB" "$HO"; do
    ip netns exec "$ns" tc qdisc del dev "$([ "$ns" = "$OB" ] && echo "$VOB" || echo "$VHO")" root 2>/dev/null
    ip netns exec "$ns" nft delete table inet lossy 2>/dev/null
  done
  echo "5 % packet loss for 6 s ($loss, ${dropped:-?} packets dropped onboard): still hovering, no failsafe"
fi

ip -n "$OB" link set "$VOB" down
pulled=$SECONDS
sleep 5
[ -z "$(state "$HO" "$WORK/ground.xml")" ] || fail "the host side still sees the robot 5 s into the pull (3 s lease)"
grep -q "robot lost: no mode state for" "$WORK/teleop.log" || fail "the joystick client did not show the robot as lost"
# Onboard, read from the launcher's log: a new participant cannot join on the downed interface.
t0=$SECONDS
until grep -q -- "-> FS_ARM_OFF" <(sed -n '/teleop lost while it had control/,$p' "$WORK/onboard.log"); do
  [ $((SECONDS - t0)) -lt 7 ] || fail "the robot did not land on the teleop failsafe and disarm during the pull"
  sleep 0.2
done
grep -q "FS_HOVER -> FS_LAND: failsafe: teleop lost while it had control" "$WORK/onboard.log" ||
  fail "the landing was not the teleop failsafe"
while [ $((SECONDS - pulled)) -lt 13 ]; do sleep 0.2; done
ip -n "$OB" link set "$VOB" up
back=$SECONDS
wait_state "$HO" "$WORK/ground.xml" FS_ARM_OFF 10 || fail "the host side did not find the robot again after the link returned"
[ "$(state "$OB" "$WORK/onboard.xml")" = FS_ARM_OFF ] || fail "onboard not disarmed after the pull"
echo "13 s pull: landed on the teleop failsafe and disarmed onboard, lost on the host side, found again $((SECONDS - back)) s after the link returned"

# On the ground: arm and stand up across the link, roll with the pad's stick, pull the cable.
# A new participant right after the link's return may go unanswered while the onboard side is
# still rediscovering the host (its leases of the host's participants ran out during the pull;
# CI, two tests at a time: "no answer within 3.0 s" for the arm, once for the stand): as an
# operator would, ask again, up to three times, only while the robot is not yet where the
# request takes it.
ask_ground() {  # VERB CHECK_CMD...: the request, and what says it has taken effect
  local verb=$1; shift
  for try in 1 2 3; do
    ip netns exec "$HO" "$BIN/delta" cmd "$verb" "${OPS[@]}" >> "$WORK/cmd.log" 2>&1 && return 0
    tail -1 "$WORK/cmd.log" | grep -q "no answer" || return 1
    "$@" && return 0
    echo "$verb for the ground phase: no answer (try $try), asking again"
  done
  return 1
}
is_armed() { [ "$(state "$HO" "$WORK/ground.xml")" = FS_ARM_ON ]; }
is_standing() { case "$(gmode "$HO" "$WORK/ground.xml")" in GM_STANDING | GM_ROLLING) return 0 ;; esac; return 1; }
ask_ground arm is_armed || fail "arm for the ground phase refused"
wait_state "$HO" "$WORK/ground.xml" FS_ARM_ON 10 || fail "not ARM_ON for the ground phase"
ask_ground stand is_standing || fail "stand across the link refused"
wait_gmode "$HO" "$WORK/ground.xml" GM_STANDING 40 || fail "not standing 40 s after the stand request"
touch "$WORK/stick"
wait_gmode "$HO" "$WORK/ground.xml" GM_ROLLING 10 || fail "the pad's stick did not roll the standing robot"
sleep 2
echo "standing up and rolling on the pad's stick across the link"
# Onboard observers started before the pull (a new participant cannot join on a downed interface).
ip netns exec "$OB" "$BIN/delta" topic echo delta/mode/state --domain "$DOMAIN" --dds-config "$WORK/onboard.xml" \
  > "$WORK/ob_mode.txt" 2>/dev/null &
PIDS+=($!)
ip netns exec "$OB" "$BIN/delta" topic echo delta/robot_state --domain "$DOMAIN" --dds-config "$WORK/onboard.xml" \
  > "$WORK/ob_state.txt" 2>/dev/null &
PIDS+=($!)
sleep 1.5
sp=$(wc -l < "$WORK/ob_state.txt")
ip -n "$OB" link set "$VOB" down
pulled=$SECONDS
t0=$SECONDS
until grep -q "failsafe: teleop silent while it rolled the robot, rolling stopped" "$WORK/onboard.log"; do
  [ $((SECONDS - t0)) -lt 5 ] || fail "the roll did not stop on the teleop failsafe during the pull"
  sleep 0.2
done
sleep 3
m0=$(wc -l < "$WORK/ob_mode.txt"); s0=$(wc -l < "$WORK/ob_state.txt")
sleep 5
# From 3 s after the stop for 5 s, as the onboard processes saw it: on its frames, and not moving.
read -r modes speed before < <(python3 - "$WORK/ob_mode.txt" "$m0" "$WORK/ob_state.txt" "$s0" "$sp" <<'PY'
import re, sys
mode_lines = open(sys.argv[1]).read().splitlines()[int(sys.argv[2]):]
modes = sorted({l.split(":")[1].strip() for l in mode_lines if l.startswith("ground_mode:")})
lines = open(sys.argv[3]).read().splitlines()
def vmax(ls):
    v = [max(abs(float(x)) for x in re.findall(r"-?[0-9.]+(?:e-?[0-9]+)?", l.split(":", 1)[1]))
         for l in ls if l.startswith("v_WC_mps:")]
    return max(v) if v else -1
print(",".join(modes) or "none", "%.3f" % vmax(lines[int(sys.argv[4]):]), "%.3f" % vmax(lines[:int(sys.argv[5])]))
PY
)
# (A stopped roll stays GM_ROLLING at zero rates, as `delta cmd roll 0` leaves it.)
case "$modes" in GM_ROLLING | GM_STANDING | GM_ROLLING,GM_STANDING) ;; *) fail "onboard ground modes 3-8 s after the stop: $modes" ;; esac
awk -v v="$speed" 'BEGIN { exit !(v >= 0 && v < 0.05) }' || fail "the CoG moved at up to $speed m/s 3-8 s after the stop"
awk -v v="$before" 'BEGIN { exit !(v >= 0.03) }' || fail "the robot was not rolling before the pull (CoG speed up to $before m/s)"
[ -z "$(state "$HO" "$WORK/ground.xml")" ] || fail "the host side still sees the robot during the second pull"
while [ $((SECONDS - pulled)) -lt 13 ]; do sleep 0.2; done
rm -f "$WORK/stick"
sleep 0.5  # the pad centres its stick before the link returns: no stale forward sample rolls it again
ip -n "$OB" link set "$VOB" up
back=$SECONDS
[ -n "$(gmode "$HO" "$WORK/ground.xml")" ] || sleep 3
[ -n "$(gmode "$HO" "$WORK/ground.xml")" ] || fail "the host side did not find the robot again after the second pull"
echo "13 s pull while rolling: the roll stopped on the teleop failsafe; CoG speed up to $before m/s before it, <= $speed m/s onboard 3-8 s after the stop ($modes at zero rates); found again $((SECONDS - back)) s after the link returned"
kill -INT "$REC_PID"
wait "$REC_PID" || fail "the host's recorder did not stop cleanly: $(tail -3 "$WORK/record.log")"
"$BIN/delta" record --info "$WORK/host.mcap" > "$WORK/host_info.txt"
grep -q "state:     complete" "$WORK/host_info.txt" || fail "the host's recording is not complete"
read -r n_states gap < <(awk '$1 == "delta/robot_state" { print $3, $7 }' "$WORK/host_info.txt")
n_requests=$(awk '$1 == "delta/mode/command" { print $3 }' "$WORK/host_info.txt")
[ "${n_states:-0}" -gt 3000 ] && [ "${n_requests:-0}" -ge 4 ] ||
  fail "the host's recording has ${n_states:-0} robot states and ${n_requests:-0} mode requests"
awk -v g="$gap" 'BEGIN { exit !(g >= 10) }' || fail "the host's recording shows no gap for the pulls (largest ${gap} s)"
sed -n '1,5p; /delta\/robot_state /p; /delta\/mode\/state /p' "$WORK/host_info.txt"
echo "host-side recording: $n_states robot states, $n_requests mode requests, largest gap ${gap} s (the pulls)"
echo "PASSED"
exit 0
