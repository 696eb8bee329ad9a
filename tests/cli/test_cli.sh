#!/usr/bin/env bash
# CLI behavior: output format, agreement with the library's methods, and errors that name
# what was wrong with a non-zero exit status.
set -u
W=$1
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }

S='{"type":"torus","major_radius":1,"minor_radius":0.4}'
B='{"type":"waves","amplitude":0.02,"fu":3,"fv":2}'
printf '0.1 0.2\n# comment\n\n0.7 0.9\n' >"$tmp/in.txt"

"$W" eval --surface "$S" --bump "$B" --input "$tmp/in.txt" >"$tmp/out" 2>"$tmp/err"
check "eval exits 0" "[ $? -eq 0 ]"
check "eval prints one line per point" "[ \$(wc -l <'$tmp/out') -eq 2 ]"
check "eval prints six %.17g numbers per line" \
  "awk 'NF!=6{exit 1} {for(i=1;i<=6;i++) if(\$i !~ /^-?[0-9.]+(e[-+][0-9]+)?\$/) exit 1}' '$tmp/out'"
check "normals are unit" "awk '{l=sqrt(\$4^2+\$5^2+\$6^2); if (l<1-1e-15||l>1+1e-15) exit 1}' '$tmp/out'"

echo "$S" >"$tmp/s.json"
"$W" eval --surface @"$tmp/s.json" --bump "$B" <"$tmp/in.txt" >"$tmp/out2"
check "@file spec and stdin give identical output" "cmp -s '$tmp/out' '$tmp/out2'"

"$W" eval --surface "$S" --bump "$B" --method first-order <"$tmp/in.txt" >"$tmp/fo"
check "first-order differs from exact on a torus" "! cmp -s '$tmp/out' '$tmp/fo'"
"$W" eval --surface "$S" --bump "$B" --method none <"$tmp/in.txt" >"$tmp/none"
check "--method none prints the undisplaced torus point" \
  "awk 'NR==1{r=sqrt(\$1^2+\$2^2); if ((r-1)^2+\$3^2 < 0.16-1e-12 || (r-1)^2+\$3^2 > 0.16+1e-12) exit 1}' '$tmp/none'"

# Errors: non-zero exit, message naming the problem, nothing on stdout.
expect_error() { # name, expected text, command...
  local name=$1 text=$2; shift 2
  "$@" >"$tmp/eo" 2>"$tmp/ee" <"${STDIN:-/dev/null}"
  local rc=$?
  check "$name: non-zero exit" "[ $rc -ne 0 ]"
  check "$name: message names it" "grep -q -- '$text' '$tmp/ee'"
  check "$name: no output" "[ ! -s '$tmp/eo' ]"
}
expect_error "negative radius" "surface.radius: must be positive, got -1" \
  "$W" eval --surface '{"type":"sphere","radius":-1}' --bump "$B"
expect_error "radius beyond the parameter range" "surface.radius: must have magnitude at most 1e30" \
  "$W" eval --surface '{"type":"sphere","radius":1e40}' --bump "$B"
expect_error "noise octaves overflowing" "bump.lacunarity: frequency" \
  "$W" eval --surface "$S" --bump '{"type":"noise","amplitude":1,"frequency":1e20,"octaves":16,"lacunarity":1e3}'
expect_error "minor >= major" "surface.minor_radius" \
  "$W" eval --surface '{"type":"torus","major_radius":1,"minor_radius":2}' --bump "$B"
expect_error "unknown bump type" "bump.type: unknown type" "$W" eval --surface "$S" --bump '{"type":"wave"}'
expect_error "missing spec file" "cannot read spec file" "$W" eval --surface @/nonexistent.json --bump "$B"
expect_error "unknown method" "method" "$W" eval --surface "$S" --bump "$B" --method blinn
printf '0.1 0.2\n0.3 abc\n' >"$tmp/bad.txt"
STDIN="$tmp/bad.txt" expect_error "malformed input line" "<stdin>:2:" "$W" eval --surface "$S" --bump "$B"
printf '0.1 nan\n' >"$tmp/nan.txt"
STDIN="$tmp/nan.txt" expect_error "NaN input" "<stdin>:1:" "$W" eval --surface "$S" --bump "$B"
expect_error "bad grid" "grid" "$W" accuracy --surface "$S" --bump "$B" --grid 1

D=$(dirname "$0")/../data
SUB="{\"type\":\"subdivision\",\"mesh\":\"$D/cube.obj\"}"
printf '0 0.5 0.5\n5 0.25 0.75\n' | "$W" eval --surface "$SUB" --bump "$B" >"$tmp/sub"
check "subdivision eval reads face u v" "[ \$(wc -l <'$tmp/sub') -eq 2 ]"
STDIN=/dev/null expect_error "bad mesh names the file" "bad/nan.obj:2: vertex 2 (counting from 1) is not finite" \
  "$W" eval --surface "{\"type\":\"subdivision\",\"mesh\":\"$D/bad/nan.obj\"}" --bump "$B"
printf '6 0.5 0.5\n' >"$tmp/face.txt"
STDIN="$tmp/face.txt" expect_error "face out of range" "face 6 out of range" "$W" eval --surface "$SUB" --bump "$B"
printf '0.5 0.5\n' >"$tmp/noface.txt"
STDIN="$tmp/noface.txt" expect_error "subdivision needs a face column" "face u v" "$W" eval --surface "$SUB" --bump "$B"
expect_error "Loop on quads" "Loop scheme takes triangles only" \
  "$W" accuracy --surface "{\"type\":\"subdivision\",\"mesh\":\"$D/cube.obj\",\"scheme\":\"loop\"}" --bump "$B"

"$W" tessellate --surface "$S" --bump "$B" --displace --resolution 8 -o "$tmp/t.obj" 2>"$tmp/te"
check "tessellate writes an OBJ" "[ \$(grep -c '^v ' '$tmp/t.obj') -eq 81 ] && [ \$(grep -c '^f ' '$tmp/t.obj') -eq 128 ]"
"$W" tessellate --surface "$SUB" --resolution 4 -o "$tmp/t.ply" 2>/dev/null
check "tessellate writes a PLY of a subdivision surface" "head -c 200 '$tmp/t.ply' | grep -q 'element vertex 150'"
# Issue 15.6: an output over the memory budget is refused before it is computed, and no file appears.
expect_error "tessellate: a huge mesh file is refused" "over the memory budget" "$W" tessellate --surface "$S" --resolution 4096 -o "$tmp/huge.obj"
check "tessellate: no file when refused" "[ ! -e '$tmp/huge.obj' ]"
expect_error "tessellate: bad resolution" "resolution" "$W" tessellate --surface "$S" --resolution 0 -o "$tmp/bad.obj"
check "tessellate: no file on error" "[ ! -e '$tmp/bad.obj' ]"
expect_error "tessellate: unknown format" "unknown mesh format" "$W" tessellate --surface "$S" -o "$tmp/bad.stl"
check "tessellate: no file for an unknown format" "[ ! -e '$tmp/bad.stl' ]"

"$W" tessellate --surface "$SUB" --resolution 4 --tangents -o "$tmp/tt.ply" 2>/dev/null
check "tessellate --tangents stores tx ty tz tw in the PLY" "head -c 400 '$tmp/tt.ply' | grep -q 'property double tw'"
expect_error "tessellate --tangents needs PLY" "needs a .ply" "$W" tessellate --surface "$S" --tangents -o "$tmp/tt.obj"
check "tessellate --tangents: no OBJ written" "[ ! -e '$tmp/tt.obj' ]"

# export: glTF with a map baked against the mesh's frame, and the engine-loss report.
"$W" export --surface "$S" --bump "$B" --resolution 8 --map-size 64 --report -o "$tmp/e.glb" >"$tmp/er" 2>/dev/null
check "export writes a .glb" "head -c 4 '$tmp/e.glb' | grep -q glTF"
check "export --report gives both bit depths and the first-order error" \
  "grep -q '8-bit quantization bound' '$tmp/er' && grep -q '16-bit map' '$tmp/er' && grep -q 'first-order' '$tmp/er'"
"$W" export --surface "$SUB" --resolution 4 -o "$tmp/e.gltf" 2>/dev/null
# Every parallel step (tessellation, MikkTSpace, the bake, PNG) gives the same bytes at any
# thread count; a bad WRINKLE_THREADS is named and ignored.
for n in 1 3; do
  WRINKLE_THREADS=$n "$W" export --surface "$SUB" --bump "$B" --resolution 24 --map-size 256 \
    -o "$tmp/t$n.glb" 2>/dev/null
done
"$W" export --surface "$S" --bump "$B" --resolution 2 --map-size 64 -o "$tmp/flat.glb" 2>"$tmp/flaterr"
check "export warns of a degenerate mesh's singular frame" "grep -q 'nearly singular' '$tmp/flaterr'"
check "export: the same file on 1 and 3 threads" "cmp -s '$tmp/t1.glb' '$tmp/t3.glb'"
WRINKLE_THREADS=many "$W" export --surface "$S" --resolution 4 -o "$tmp/t.glb" 2>"$tmp/terr"
check "a bad WRINKLE_THREADS is named" "grep -q \"ignoring WRINKLE_THREADS='many'\" '$tmp/terr'"
check "export writes a .gltf of a subdivision surface" "grep -q '\"TANGENT\"' '$tmp/e.gltf'"
expect_error "export: a bump needs a map or --displace" "needs --map-size" \
  "$W" export --surface "$S" --bump "$B" -o "$tmp/e2.glb"
check "export: no file on error" "[ ! -e '$tmp/e2.glb' ]"
expect_error "export: wrong extension" ".glb or .gltf" "$W" export --surface "$S" -o "$tmp/e.obj"

"$W" bake --surface "$S" --bump "$B" --size 16 --bits 16 -o "$tmp/n.png" 2>/dev/null
check "bake writes a PNG" "head -c 8 '$tmp/n.png' | grep -q PNG"
"$W" bake --surface "$SUB" --bump "$B" --size 64 --resolution 4 -o "$tmp/na.png" 2>"$tmp/nae"
check "bake: a multi-face surface bakes into its atlas" "head -c 8 '$tmp/na.png' | grep -q PNG && grep -q 'generated atlas' '$tmp/nae'"
expect_error "bake: charts that do not fit" "do not fit" "$W" bake --surface "$SUB" --bump "$B" --size 16 -o "$tmp/nb.png"
check "bake: no file on error" "[ ! -e '$tmp/nb.png' ]"

# composite: blend two baked maps with GL 8-bit arithmetic; the result must be the blend model.
"$W" bake --surface "$S" --bump "$B" --size 8 -o "$tmp/a.png" 2>/dev/null
"$W" bake --surface "$S" --bump '{"type":"none"}' --size 8 -o "$tmp/b.png" 2>/dev/null
"$W" composite --src "$tmp/a.png" --dst "$tmp/b.png" --func ONE,ZERO --equation ADD -o "$tmp/c.png"
check "composite ONE,ZERO writes a PNG" "head -c 8 '$tmp/c.png' | grep -q PNG"
"$W" composite --src "$tmp/a.png" --dst "$tmp/b.png" --func CONSTANT_ALPHA,ONE_MINUS_CONSTANT_ALPHA \
  --constant 0,0,0,0.5 -o "$tmp/d.png"
check "composite with a constant writes a PNG" "head -c 8 '$tmp/d.png' | grep -q PNG"
expect_error "composite: a bad constant is named" "--constant: .0.5x. is not a finite number" "$W" composite --src "$tmp/a.png" --dst "$tmp/b.png" --func SRC_ALPHA,ONE --constant 0,0,0,0.5x -o "$tmp/e.png"
expect_error "composite: unknown factor" "unknown blend factor" \
  "$W" composite --src "$tmp/a.png" --dst "$tmp/b.png" --func HALF,ONE -o "$tmp/e.png"
check "composite: no file on error" "[ ! -e '$tmp/e.png' ]"
"$W" bake --surface "$S" --bump "$B" --size 4 -o "$tmp/small.png" 2>/dev/null
expect_error "composite: size mismatch" "is 4 x 4 but" \
  "$W" composite --src "$tmp/small.png" --dst "$tmp/b.png" --func ONE,ONE -o "$tmp/f.png"

"$W" render "$(dirname "$0")/../../bench/scenes/torus_bump.json" --width 64 --height 36 -o "$tmp/r.png" 2>/dev/null
check "render writes the benchmark scene" "head -c 8 '$tmp/r.png' | grep -q PNG"
echo '{"camera":{"view":[]},"objects":[{"surface":{"type":"torus","major_radius":1,"minor_radius":3}}]}' >"$tmp/bad.json"
expect_error "render: bad scene" "scene.objects\[0\].surface.minor_radius" "$W" render "$tmp/bad.json" -o "$tmp/bad.png"
check "render: no file on error" "[ ! -e '$tmp/bad.png' ]"
SCENE="$(dirname "$0")/../../bench/scenes/torus_bump.json"
"$W" average "$tmp/a.png" "$tmp/b.png" "$tmp/a.png" -o "$tmp/avg.png" 2>"$tmp/avg.log"
check "average of three 8-bit images uses the GL arithmetic" "grep -q 'GL 8-bit' '$tmp/avg.log'"
"$W" average "$tmp/a.png" "$tmp/a.png" -o "$tmp/same.png" 2>/dev/null
check "average writes a PNG" "head -c 8 '$tmp/same.png' | grep -q PNG"
expect_error "average: size mismatch" "is 8 x 8 but" "$W" average "$tmp/small.png" "$tmp/b.png" -o "$tmp/g.png"
check "average: no file on error" "[ ! -e '$tmp/g.png' ]"
"$W" render "$SCENE" --width 150 --height 90 --threads 1 -o "$tmp/t1.png" 2>/dev/null
"$W" render "$SCENE" --width 150 --height 90 --threads 2 -o "$tmp/t2.png" 2>/dev/null
check "render: 1 and 2 threads give identical files" "cmp -s '$tmp/t1.png' '$tmp/t2.png'"
check "render: the image is not blank" "[ \$(od -An -tu1 -v '$tmp/t1.png' | wc -w) -gt 1000 ]"
WRINKLE_PROGRESS_AFTER=0 "$W" render "$SCENE" --width 150 --height 90 -o "$tmp/t3.png" 2>"$tmp/progress"
check "render: progress bar on stderr" "grep -q 'rendering \[#*\] 100%' '$tmp/progress'"
# Issue 15.6: not a terminal, so no carriage-return flood: one line at the end.
check "render: one progress line when stderr is a file" "[ \$(grep -c rendering '$tmp/progress') -eq 1 ] && ! grep -q \$'\\r' '$tmp/progress'"
if command -v script >/dev/null; then  # a pseudo-terminal (util-linux): the bar redraws in place
  WRINKLE_PROGRESS_AFTER=0 script -qec "'$W' render '$SCENE' --width 150 --height 90 -o '$tmp/t3b.png'" /dev/null >"$tmp/progress_tty" 2>&1
  check "render: a redrawn bar on a terminal" "grep -q \$'\\r'wrinkle '$tmp/progress_tty' && grep -q '100%' '$tmp/progress_tty'"
fi
"$W" render "$SCENE" --width 150 --height 90 -o "$tmp/t4.png" 2>"$tmp/quiet"
check "render: no progress bar for a quick render" "! grep -q rendering '$tmp/quiet'"
expect_error "render: bad thread count" "threads" "$W" render "$SCENE" --threads 0 -o "$tmp/t5.png"
# MSAA and the supersampled reference (issue 19).
"$W" render "$SCENE" --width 150 --height 90 --samples 4 --threads 1 -o "$tmp/m1.png" 2>/dev/null
"$W" render "$SCENE" --width 150 --height 90 --samples 4 --threads 2 -o "$tmp/m2.png" 2>/dev/null
check "render --samples 4: 1 and 2 threads give identical files" "cmp -s '$tmp/m1.png' '$tmp/m2.png'"
check "render --samples 4 differs from 1x" "! cmp -s '$tmp/m1.png' '$tmp/t1.png'"
expect_error "render: --samples 3" "samples" "$W" render "$SCENE" --samples 3 -o "$tmp/m3.png"
check "render --samples 3: no file" "[ ! -e '$tmp/m3.png' ]"
expect_error "render: scene samples 5" "settings.samples" "$W" render '{"settings":{"samples":5}}' -o "$tmp/m4.png"
"$W" render "$SCENE" --width 40 --height 24 --supersample 3 -o "$tmp/ss.png" 2>/dev/null
check "render --supersample writes a PNG" "head -c 8 '$tmp/ss.png' | grep -q PNG"

"$W" accuracy --surface "$S" --bump "$B" --grid 16 >"$tmp/acc"
check "accuracy exits 0" "[ $? -eq 0 ]"
check "accuracy reports a slope near 2" \
  "awk '/log-log slope/{for(i=1;i<=NF;i++) if(\$i==\"first-order\"){s=\$(i+1); sub(\",\",\"\",s); if (s<1.95||s>2.05) exit 1; found=1}} END{exit !found}' '$tmp/acc'"
check "accuracy reports bound >= error" "grep -q 'bound >= error at every point: yes' '$tmp/acc'"
"$W" accuracy --surface "$S" --bump "$B" --grid 16 --json "$tmp/acc.json" >"$tmp/acc2"
check "accuracy --json prints the same table" "cmp -s '$tmp/acc' '$tmp/acc2'"
check "accuracy --json: the report's slope and grid as printed" \
  "python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"grid\"]==16 and r[\"points\"]==256 and 1.95<r[\"slope\"]<2.05 and r[\"bound_violations\"]==0 and len(r[\"convergence\"][\"eps\"])>3' '$tmp/acc.json'"
expect_error "accuracy --json: unwritable path" "cannot create" "$W" accuracy --surface "$S" --bump "$B" --grid 4 --json /nonexistent-folder/r.json
"$W" --help >/dev/null && "$W" eval --help | grep -q -- "--method"
check "--help works" "[ $? -eq 0 ]"

exit $fail
