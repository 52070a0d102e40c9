#!/bin/sh
# Seed corpora for the softao fuzzers: make_corpus.sh OUT_DIR [ASSIMP_GLTF2_DIR]
#   OUT_DIR/gltf  Debian's assimp-testmodels glTF2 files (<= 128 KiB; external .bin buffers
#                 inlined as data URIs, because the fuzzer gives no scene folder) + small
#                 generated .gltf/.glb files
#   OUT_DIR/pfm   small generated PFM files (1 and 3 channels, both byte orders)
#   OUT_DIR/cli   `softao render` argument lists, NUL-separated
# Only POSIX sh, coreutils and sed; the folders are recreated from scratch each time.
set -eu
out=${1:?usage: make_corpus.sh OUT_DIR [ASSIMP_GLTF2_DIR]}
assimp=${2:-/usr/share/assimp/models/glTF2}
rm -rf "$out/gltf" "$out/pfm" "$out/cli"
mkdir -p "$out/gltf" "$out/pfm" "$out/cli"

# --- glTF: the assimp test models --------------------------------------------------------------
count=0
if [ -d "$assimp" ]; then
  for file in $(find "$assimp" -type f \( -name '*.gltf' -o -name '*.glb' \) -size -129k | sort); do
    count=$((count + 1))
    name=$(printf '%03d_%s' "$count" "$(basename "$file")")
    case "$file" in
      *.gltf)
        cp "$file" "$out/gltf/$name"
        # Inline each small external buffer next to the file as a base64 data URI.
        dir=$(dirname "$file")
        for bin in $(grep -o '"[^"/]*\.bin"' "$file" | tr -d '"' | sort -u); do
          if [ -f "$dir/$bin" ] && [ "$(wc -c < "$dir/$bin")" -le 65536 ]; then
            data=$(base64 -w0 "$dir/$bin")
            sed -i "s#\"$bin\"#\"data:application/octet-stream;base64,$data\"#g" "$out/gltf/$name"
          fi
        done
        ;;
      *) cp "$file" "$out/gltf/$name" ;;
    esac
  done
else
  echo "make_corpus.sh: $assimp not found, using generated glTF seeds only" >&2
fi

# --- glTF: small generated files ---------------------------------------------------------------
# One triangle (0,0,0) (1,0,0) (0,1,0) as 36 bytes of little-endian floats.
tri_b64=AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA
cat > "$out/gltf/g_triangle.gltf" <<JSON
{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
"nodes":[{"mesh":0,"translation":[1,2,3],"rotation":[0,0,0,1],"scale":[1,1,1]}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0}]}],
"materials":[{"doubleSided":true,"pbrMetallicRoughness":{"baseColorFactor":[1,0.5,0.25,1]}}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},
{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}],
"bufferViews":[{"buffer":0,"byteLength":36},{"buffer":1,"byteLength":6}],
"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,$tri_b64"},
{"byteLength":6,"uri":"data:application/octet-stream;base64,AAABAAIA"}]}
JSON
cat > "$out/gltf/g_sparse_strip.gltf" <<JSON
{"asset":{"version":"2.0"},"nodes":[{"mesh":0,"children":[1]},{"mesh":0,"matrix":[1,0,0,0,0,1,0,0,0,0,1,0,5,0,0,1]}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0},"mode":5},{"attributes":{"POSITION":0},"mode":6}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",
"sparse":{"count":1,"indices":{"bufferView":1,"componentType":5121},"values":{"bufferView":2}}}],
"bufferViews":[{"buffer":0,"byteLength":36},{"buffer":1,"byteLength":1},{"buffer":0,"byteOffset":24,"byteLength":12}],
"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,$tri_b64"},
{"byteLength":1,"uri":"data:application/octet-stream;base64,AQ=="}],
"cameras":[{"type":"perspective","perspective":{"yfov":0.8,"znear":0.1,"zfar":100}}]}
JSON

# A GLB with the triangle: 12-byte header, JSON chunk, BIN chunk (all lengths little-endian).
u32() { printf "$(printf '\\%03o\\%03o\\%03o\\%03o' $(($1 & 255)) $((($1 >> 8) & 255)) $((($1 >> 16) & 255)) $((($1 >> 24) & 255)))"; }
json='{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],"bufferViews":[{"buffer":0,"byteLength":36}],"buffers":[{"byteLength":36}]}'
while [ $(( ${#json} % 4 )) -ne 0 ]; do json="$json "; done
total=$((12 + 8 + ${#json} + 8 + 36))
{
  printf 'glTF'; u32 2; u32 "$total"
  u32 "${#json}"; printf 'JSON'; printf '%s' "$json"
  u32 36; printf 'BIN\000'; printf '%s' "$tri_b64" | base64 -d
} > "$out/gltf/g_triangle.glb"

# --- PFM -------------------------------------------------------------------------------------
{ printf 'Pf\n2 2\n-1.0\n'; printf '\000\000\200\077\000\000\000\100\000\000\100\100\000\000\200\100'; } > "$out/pfm/gray_le.pfm"
{ printf 'Pf\n1 1\n1.0\n'; printf '\077\200\000\000'; } > "$out/pfm/gray_be.pfm"
{ printf 'PF\r\n1 2\r\n-2.5\r\n'; head -c 24 /dev/zero; } > "$out/pfm/rgb_crlf.pfm"
{ printf 'PF\n1 1\n-1\n'; printf '\000\000\300\177\000\000\200\177\000\000\200\377'; } > "$out/pfm/rgb_nan_inf.pfm"

# --- CLI: one argument list per file, NUL-separated ------------------------------------------
args() { name=$1; shift; : > "$out/cli/$name"; first=1; for a in "$@"; do
  if [ $first -eq 0 ]; then printf '\000' >> "$out/cli/$name"; fi; first=0; printf '%s' "$a" >> "$out/cli/$name"; done; }
args defaults builtin:default
args size --size 64x48 --threads 2 --simd scalar
args camera scene.gltf --eye 1,2,3 --target=0,0,0 --up 0,1,0 --fov 45 --near 0.01 --far 100
args hbao --ao hbao --radius 0.5 --directions 8 --steps 6 --angle-bias 0.5236 --attenuation 1 --contrast 1
args ssao --ao=ssao --samples 16 --ssao-bias 0 --blur gaussian --blur-radius 4 --blur-sharpness 100
args raytrace --ao raytrace --samples 64 --blur none --repeat 3 -v
args outputs -o out.ppm --ao-out ao.pfm --depth-out depth.png --normal-out n.pfm --stats-json -
args misc --camera front --unsharp-strength 2 --ao unsharp -- --odd-scene.glb
args help --help --list-builtins
echo "make_corpus.sh: $(ls "$out/gltf" | wc -l) glTF, $(ls "$out/pfm" | wc -l) PFM, $(ls "$out/cli" | wc -l) CLI seeds in $out"
