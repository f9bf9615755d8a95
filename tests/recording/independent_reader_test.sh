#!/usr/bin/env bash
# DELTA's recordings read by an independent MCAP reader (@mcap/core and Foxglove's OMG IDL decoder,
# tests/recording/mcap_check, installed by ./delta setup from its lockfile): a lockstep hover
# recorded with --record opens with the indexed reader, every message decodes from the schema in
# the file, the counts match the statistics, and the decoded positions, thrusts and joint angles
# are the scenario's CSV; one sample of every DELTA type decodes with its values; a recording cut
# off mid-chunk reads with the stream reader up to the same message delta record --info counts.
#   independent_reader_test.sh BIN_DIR SOURCE_DIR DOMAIN      (exit 77: skipped, with the reason)
set -euo pipefail
BIN=$1 SRC=$2 DOMAIN=$3
CHECK="$SRC/tests/recording/mcap_check"
if ! command -v node >/dev/null; then
  echo "SKIP: no node (./delta setup installs Debian's nodejs)"
  exit 77
fi
if [ ! -d "$CHECK/node_modules/@mcap/core" ]; then
  echo "SKIP: $CHECK/node_modules is missing (./delta setup runs npm ci there; was the npm registry reachable?)"
  exit 77
fi
WORK=$(mktemp -d /tmp/delta_mcap_reader.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
export DELTA_BIN_DIR="$BIN"
fail() { echo "FAIL: $*" >&2; exit 1; }

echo "== the hover's recording against its CSV"
(cd "$SRC" && "$BIN/delta" scenario run hover --lockstep --container --record --domain "$DOMAIN" --out "$WORK/hover" \
  >"$WORK/hover.log" 2>&1) || { tail -20 "$WORK/hover.log"; fail "the hover did not pass"; }
node "$CHECK/check_mcap.mjs" "$WORK/hover/hover.mcap" --csv "$WORK/hover/hover.csv" \
  --compare delta/robot_state:p_WC_m:x_m,y_m,z_m \
  --compare delta/spinal/command:thrust_N:thrust1_N,thrust2_N,thrust3_N \
  --compare delta/robot_state:joint_angle_rad:q1_rad,q2_rad >"$WORK/hover.json"
python3 - "$WORK/hover.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print("messages", d["messages"], "chunks", d["chunks"], "channels", d["channels"], "csv", d["csv"])
assert d["complete"] and d["chunks"] > 10, d
for t in ("delta/robot_state", "delta/spinal/command", "delta/mode/state", "delta/imu", "delta/mocap/pose"):
    assert d["counts"].get(t, 0) > 100, (t, d["counts"].get(t))
assert d["first"]["delta/mode/command"]["source"] == "scenario", d["first"]["delta/mode/command"]
PY

echo "== one sample of every DELTA type"
DELTA_EVERY_TYPE_MCAP="$WORK/every.mcap" "$BIN/recording_tests" \
  --gtest_filter='RecorderTypesTest.OneSampleOfEveryDeltaTypeIsRecordedAndDecodesBack' >"$WORK/every.log" 2>&1 ||
  { cat "$WORK/every.log"; fail "the every-type recording test failed"; }
node "$CHECK/check_mcap.mjs" "$WORK/every.mcap" >"$WORK/every.json"
python3 - "$WORK/every.json" "$SRC/idl" <<'PY'
import glob, json, re, sys
d = json.load(open(sys.argv[1]))
structs = set()
for f in glob.glob(sys.argv[2] + "/*.idl"):
    structs |= set(re.findall(r"struct\s+(\w+)", open(f).read()))
decoded = {t.split("::")[-1] for t in d["types"].values()}
missing = structs - decoded
assert not missing, f"types not decoded: {missing}"
seqs = [v["header"]["seq"] for v in d["first"].values() if "header" in v]
assert seqs == sorted(seqs) and seqs[0] == 101 and len(set(seqs)) == len(seqs), seqs
print(f"decoded {len(decoded)} of {len(structs)} IDL structs, header.seq {seqs[0]}..{seqs[-1]}")
PY

echo "== a recording cut off in the middle"
head -c $(($(stat -c %s "$WORK/hover/hover.mcap") / 2)) "$WORK/hover/hover.mcap" >"$WORK/cut.mcap"
node "$CHECK/check_mcap.mjs" "$WORK/cut.mcap" --expect-truncated >"$WORK/cut.json"
"$BIN/delta" record --info "$WORK/cut.mcap" >"$WORK/cut.txt"
grep -q "TRUNCATED" "$WORK/cut.txt" || fail "delta record --info does not call the cut file truncated"
OURS=$(awk '/^messages:/ { print $2 }' "$WORK/cut.txt")
THEIRS=$(python3 -c "import json; print(json.load(open('$WORK/cut.json'))['messages'])")
echo "cut file: delta reads $OURS messages, @mcap/core's stream reader $THEIRS"
[ "$OURS" = "$THEIRS" ] && [ "$OURS" -gt 1000 ] || fail "the readers disagree on the cut file ($OURS vs $THEIRS)"
echo "PASS"
