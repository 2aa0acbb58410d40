#!/bin/sh
# Seed corpus for the fuzz targets from ../shared/assets: every .glb and self-contained .gltf, and
# each .gltf with external files converted to GLB by our own anim-retime --scale 1; each seed gets the
# fuzz header (zeros, and a second fixed pattern so that other options run too). Plus uri seeds.
# Usage: make_corpus.sh BUILD_DIR ASSETS_DIR OUT_DIR [MAX_BYTES]   (larger seeds are left out;
# default 1 MB. Smaller seeds run many times faster: a 600 kB JSON costs ~100x a 15 kB one.)
set -eu
build=$1
assets=$2
out=$3
retime=$build/bin/anim-retime
max_bytes=${4:-1048576}
rm -rf "$out"
mkdir -p "$out/doc" "$out/uri"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
head -c 16 /dev/zero > "$tmp/h0"
printf '\001\101\203\305\027\131\233\335\057\141\243\345\067\171\273\375' > "$tmp/h1"

add_doc() {  # FILE NAME
  [ "$(wc -c < "$1")" -le "$max_bytes" ] || { echo "skipped (over $max_bytes bytes): $2" >&2; return 0; }
  cat "$tmp/h0" "$1" > "$out/doc/$2.0"
  cat "$tmp/h1" "$1" > "$out/doc/$2.1"
}

for file in $(find "$assets" -name '*.glb' -o -name '*.gltf' | sort); do
  name=$(echo "${file#"$assets"/}" | tr '/' '_')
  case $file in
    *.glb) add_doc "$file" "$name" ;;
    *.gltf)
      # uris that are not data URIs name files beside it: convert so the seed is self-contained.
      external=$(grep -o '"uri"[[:space:]]*:[[:space:]]*"[^"]\{0,5\}' "$file" | grep -vc '"data:' || true)
      if [ "$external" -eq 0 ]; then
        add_doc "$file" "$name"
      else
        "$retime" -q --scale 1 -o "$tmp/converted.glb" "$file"
        add_doc "$tmp/converted.glb" "$name.glb"
        if "$retime" -q --scale 1 --format embedded -o "$tmp/converted.gltf" "$file"; then
          add_doc "$tmp/converted.gltf" "$name.embedded"
        fi
      fi
      # The uris themselves seed the uri target.
      grep -o '"uri"[[:space:]]*:[[:space:]]*"[^"]\{0,200\}' "$file" | sed 's/.*"//' | head -3 |
        while read -r uri; do printf '%s' "$uri" > "$out/uri/$(printf '%s' "$uri" | cksum | cut -d' ' -f1)"; done
      ;;
  esac
done

# Hostile and edge-case uris (the policy's cases; see docs/reliability.md).
i=0
for uri in '../../../../etc/passwd' '%2Fetc%2Fpasswd' '%2Fproc%2Fself%2Fenviron' 'file:///etc/passwd' \
           'a%20b.png' 'textures/./a.png' 'a/../../b.bin' 'http://example.com/a.bin' 'C:%5Cwin.ini' \
           'data:application/octet-stream;base64,AAECAwQ=' 'data:image/png;base64,iVBORw0KGgo=' \
           'data:;base64,' 'data:text/plain,hello' '%' '%zz' 'a%00b' '//host/share' 'AAAA' 'QUJD='; do
  printf '%s' "$uri" > "$out/uri/edge$i"
  i=$((i + 1))
done
# BVH seeds (fuzz-bvh as they are; fuzz-op-import after the header): the sample take and small files
# with every construct of the reader.
mkdir -p "$out/bvh" "$out/bvh-op"
here=$(cd "$(dirname "$0")" && pwd)
cp "$here/../samples/mocap.bvh" "$out/bvh/mocap.bvh"
printf 'HIERARCHY\r\nROOT A\r\n{\r\n\tOFFSET 0 1e1 -0\r\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\r\n\tJOINT B\r\n\t{\r\n\t\tOFFSET 0 1 0\r\n\t\tCHANNELS 4 Yrotation Xposition Zrotation Xrotation\r\n\t\tEnd Site\r\n\t\t{\r\n\t\t\tOFFSET 0 1 0\r\n\t\t}\r\n\t}\r\n}\r\nROOT C {\r\n OFFSET 1 0 0\r\n CHANNELS 1 Zrotation\r\n}\r\nMOTION\r\nFrames: 2\r\nFrame Time: 0.04\r\n1 2 3 10 20 30 40 0.5 50 60 70\r\n-1 -2 -3 190 -20 +30 4e1 0.5 50 60 -70\r\n' > "$out/bvh/small.bvh"
for f in "$out"/bvh/*.bvh; do
  cat "$tmp/h0" "$f" > "$out/bvh-op/$(basename "$f").0"
  cat "$tmp/h1" "$f" > "$out/bvh-op/$(basename "$f").1"
done
echo "corpus: $(ls "$out/doc" | wc -l) document seeds, $(ls "$out/uri" | wc -l) uri seeds in $out"
