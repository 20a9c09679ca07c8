#!/usr/bin/env bash
# Reads `perform-cli run --mcap --geojson` output with other implementations (PyPI packages
# in a throwaway venv under /tmp; nothing of them is kept in this repository):
#   - every MCAP file with the `mcap` reader (1.6), every protobuf message decoded by
#     `mcap-protobuf-support` (0.6) from the FileDescriptorSet stored in the file (so the
#     schemas are checked, not only the bytes), every JSON message validated against its
#     channel's JSON Schema by `jsonschema` (4); per run: message counts against the
#     trajectory CSV, the file's time range, log times non-decreasing, and every pose
#     equal to its CSV row;
#   - runs.geojson with the `geojson` package (3.3: RFC 7946 validity), and every trajectory
#     vertex taken back to the scenario's frame by PROJ (pyproj 3.7: geocentric, then the
#     topocentric conversion at the [origin]), within 1e-6 m of the CSV row.
# Exit 0 when all is well.
#
# Usage: scripts/export-check.sh [OUT_DIR]   (default: target/export-check)
# PERFORM_CLI=path/to/perform-cli uses that binary instead of building one;
# EXPORT_VENV=DIR a venv to use or make (default /tmp/perform-export-venv).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-target/export-check}"
venv="${EXPORT_VENV:-/tmp/perform-export-venv}"

if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import mcap_protobuf, pyproj, geojson, jsonschema" 2>/dev/null; then
    echo "export-check: installing mcap, mcap-protobuf-support, pyproj, geojson, jsonschema into $venv"
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet mcap==1.6.0 mcap-protobuf-support==0.6.0 pyproj==3.7.2 \
        geojson==3.3.0 jsonschema==4.26.0
fi

cli="${PERFORM_CLI:-}"
if [ -z "$cli" ]; then
    cargo build -q -p perform-cli --locked
    cli=./target/debug/perform-cli
fi

rm -rf "$out"
"$cli" run fixtures/case-study-2.toml --fast --no-figures --mcap --geojson --out "$out" > /dev/null

"$venv/bin/python" - "$out" <<'EOF'
import csv, json, math, pathlib, sys
import geojson, jsonschema
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory
from pyproj import Transformer

out = pathlib.Path(sys.argv[1])
report = json.loads((out / "report.json").read_text())
decoders = DecoderFactory()
checked = 0
for run in report["runs"]:
    rows = list(csv.DictReader(open(out / run["trajectory_csv"])))
    events = sum(len(json.loads(r["events"])) for r in rows if r["events"])
    flown = sum(1 for t in run["tasks"] if t["end_time"] is not None)
    path = out / run["trajectory_csv"].replace(".csv", ".mcap")
    with open(path, "rb") as f:
        reader = make_reader(f)
        stats = reader.get_summary().statistics
        counts, poses, last = {}, [], -1
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            assert message.log_time >= last, f"{path}: log times go back"
            last = message.log_time
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            if channel.message_encoding == "json":
                jsonschema.validate(json.loads(message.data), json.loads(schema.data))
                continue
            decoded = decoders.decoder_for(channel.message_encoding, schema)(message.data)
            if channel.topic == "/vehicle/pose":
                poses.append((message.log_time, decoded))
    n = len(rows)
    assert counts["/vehicle/pose"] == counts["/vehicle/state"] == n, (path, counts, n)
    assert counts["/events"] == events + 2 * flown, (path, counts["/events"], events, flown)
    assert stats.message_start_time == round(float(rows[0]["t"]) * 1e9)
    assert stats.message_end_time == round(float(rows[-1]["t"]) * 1e9)
    for (t, p), r in zip(poses, rows):
        q = p.pose.orientation
        assert (p.pose.position.x, p.pose.position.y) == (float(r["x"]), float(r["y"]))
        yaw = 2 * math.atan2(q.z, q.w)
        assert abs(math.remainder(yaw - float(r["heading_rad"]), math.tau)) < 1e-12
        assert t == round(float(r["t"]) * 1e9)
    checked += sum(counts.values())
    print(f"export-check: {path.name}: {sum(counts.values())} messages on {len(counts)} topics decoded, {n} poses equal to the CSV")

text = (out / "runs.geojson").read_text()
valid = geojson.loads(text)
assert valid.is_valid, valid.errors()
# The geojson package rounds coordinates to 6 decimals (0.1 m) as it loads them: the
# vertices are read with json, at the precision written.
fc = json.loads(text)
origin = fc["perform"]["origin"]
assert origin["projection"] == "tangent"
enu = Transformer.from_pipeline(
    "+proj=pipeline +step +proj=cart +ellps=WGS84 "
    f"+step +proj=topocentric +ellps=WGS84 +lat_0={origin['lat']} +lon_0={origin['lon']} +h_0=0")
worst = 0.0
for f in fc["features"]:
    if f["properties"]["kind"] != "trajectory":
        continue
    run = next(r for r in report["runs"] if r["autonomy"] == f["properties"]["autonomy"])
    rows = list(csv.DictReader(open(out / run["trajectory_csv"])))
    coords = f["geometry"]["coordinates"]
    assert len(coords) == len(rows)
    for (lon, lat), r in zip(coords, rows):
        e, n, _ = enu.transform(lon, lat, 0.0)
        worst = max(worst, math.hypot(e - float(r["x"]), n - float(r["y"])))
assert worst < 1e-6, worst
print(f"export-check: runs.geojson valid, {len(fc['features'])} features; trajectory vertices back through PROJ within {worst:.1e} m")
EOF
echo "export-check: ok"
