#!/usr/bin/env bash
# Fetches the real sample volumes of SPEC §3 from Debian's archive into DIR, with no install and
# no root (apt-get download + dpkg-deb -x; the .debs are cached in .cache/debs at the repo root):
#   cranium.raw, cranium.nhdr    head CT from invesalius-examples (int16 HU, detached NRRD header)
#   ch2.nii.gz                   Colin27 T1 MRI from mricron-data
#   aal.nii.gz, aal.nii.txt, aal.nii.lut   AAL atlas (116 labels), its names and colours
# Usage: scripts/fetch-samples.sh DIR     Idempotent: files already complete in DIR are kept.
set -euo pipefail

if [ $# -ne 1 ] || [ "$1" = "-h" ] || [ "$1" = "--help" ]; then
    sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
fi
dir=$1
root=$(cd "$(dirname "$0")/.." && pwd)
cache=$root/.cache/debs
mkdir -p "$cache" "$dir"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

die() { echo "fetch-samples: error: $*" >&2; exit 1; }

# The cached .deb of a package, downloaded when missing. When the download fails and we are
# root, the package lists may be stale or absent: refresh them once and retry.
updated=0
deb_of() {
    local pkg=$1 deb
    deb=$(ls "$cache/${pkg}"_*.deb 2>/dev/null | head -n 1 || true)
    if [ -z "$deb" ]; then
        local opts=()
        [ "$(id -u)" = 0 ] && opts=(-o APT::Sandbox::User=root) # _apt cannot write the cache
        if ! (cd "$cache" && apt-get download -q "${opts[@]}" "$pkg" >&2); then
            [ "$(id -u)" = 0 ] || die "apt-get download $pkg failed (run 'apt-get update' as root once)"
            if [ $updated = 0 ]; then apt-get update -qq >&2; updated=1; fi
            (cd "$cache" && apt-get download -q "${opts[@]}" "$pkg" >&2) || die "apt-get download $pkg failed"
        fi
        deb=$(ls "$cache/${pkg}"_*.deb 2>/dev/null | head -n 1 || true)
        [ -n "$deb" ] || die "apt-get download $pkg left no .deb in $cache"
    fi
    echo "$deb"
}

# The path inside a .deb of its one member whose name ends in /NAME (without the leading ./).
member() {
    local deb=$1 name=$2 path
    path=$(dpkg-deb -c "$deb" | awk '{print $NF}' | grep -E "/${name//./\\.}\$" | head -n 1 || true)
    [ -n "$path" ] || die "$(basename "$deb") has no file named $name"
    echo "${path#./}"
}

bytes() { stat -c %s "$1"; }

# Copies SRC to DIR/NAME unless an identical file is there (through a temp file: never half).
install_file() {
    local src=$1 dst=$dir/$2
    if [ -f "$dst" ] && cmp -s "$src" "$dst"; then
        echo "kept  $dst ($(bytes "$dst") bytes, already there)"
        return
    fi
    cp "$src" "$dst.tmp.$$" && mv -f "$dst.tmp.$$" "$dst"
    echo "wrote $dst ($(bytes "$dst") bytes)"
}

# --- Cranium: invesalius-examples' Cranium.inv3 is a gzip tar holding main.plist + matrix.dat.
cranium() {
    local sx=256 sy=256 sz=108 type=int16 endian=little bpv=2
    local spx=0.957031 spy=0.957031 spz=1.5
    local expected=$((sx * sy * sz * bpv))
    if [ -f "$dir/cranium.nhdr" ] && [ -f "$dir/cranium.raw" ] &&
        [ "$(bytes "$dir/cranium.raw")" = "$expected" ]; then
        echo "kept  $dir/cranium.raw ($expected bytes, already there)"
        # The header rewritten from its own fields (an older one lacked the orientation).
        local old
        old=$(awk -F': ' '$1 == "type" { t = $2 } $1 == "endian" { e = $2 } $1 == "sizes" { s = $2 }
                          $1 == "spacings" || $1 == "# svr_spacings" { p = $2 }
                          END { if (s != "" && p != "") print s, t, (e == "" ? "little" : e), p }' \
              "$dir/cranium.nhdr")
        if [ -n "$old" ]; then
            read -r sx sy sz type endian spx spy spz <<<"$old"
            cranium_header "$sx" "$sy" "$sz" "$type" "$endian" "$bpv" "$spx" "$spy" "$spz" \
                "$(sed -n 's/^# Cranium head CT, from Debian.s invesalius-examples (\(.*\))$/\1/p' "$dir/cranium.nhdr")"
        else
            echo "kept  $dir/cranium.nhdr (already there)"
        fi
        return
    fi
    local deb inv3
    deb=$(deb_of invesalius-examples)
    inv3=$(member "$deb" Cranium.inv3)
    mkdir -p "$tmp/inv" "$tmp/inv3"
    dpkg-deb -x "$deb" "$tmp/inv"
    local matrix plist
    matrix=$(tar -tzf "$tmp/inv/$inv3" | grep -E '(^|/)matrix\.dat$' | head -n 1 || true)
    [ -n "$matrix" ] || die "$inv3 holds no matrix.dat"
    plist=$(tar -tzf "$tmp/inv/$inv3" | grep -E '(^|/)main\.plist$' | head -n 1 || true)
    tar -xzf "$tmp/inv/$inv3" -C "$tmp/inv3" "$matrix" ${plist:+"$plist"}

    # main.plist's matrix entry: shape (z, y, x), dtype, spacing (x, y, z). Known values otherwise.
    if [ -n "$plist" ] && command -v python3 >/dev/null; then
        local fields
        if fields=$(python3 - "$tmp/inv3/$plist" <<'EOF'
import plistlib, sys
p = plistlib.load(open(sys.argv[1], 'rb'))
m = p['matrix']
z, y, x = (int(v) for v in m['shape'])
dtype = str(m.get('dtype', 'int16'))
endian = 'big' if dtype.startswith('>') else 'little'
t = dtype.lstrip('<>=|')
t = {'i2': 'int16', 'u2': 'uint16', 'i1': 'int8', 'u1': 'uint8', 'f4': 'float'}.get(t, t)
size = {'int16': 2, 'uint16': 2, 'int8': 1, 'uint8': 1, 'float32': 4, 'float': 4}[t]
sx, sy, sz = (float(v) for v in p['spacing'])
print(x, y, z, t, endian, size, repr(sx), repr(sy), repr(sz))
EOF
        ); then
            read -r sx sy sz type endian bpv spx spy spz <<<"$fields"
        else
            echo "fetch-samples: main.plist unreadable, using the known shape 256x256x108 int16" >&2
        fi
    fi
    expected=$((sx * sy * sz * bpv))
    local got
    got=$(bytes "$tmp/inv3/$matrix")
    [ "$got" = "$expected" ] ||
        die "$inv3: $matrix has $got bytes, expected $expected (${sx}x${sy}x${sz} $type)"

    mv -f "$tmp/inv3/$matrix" "$dir/cranium.raw.tmp.$$"
    chmod 644 "$dir/cranium.raw.tmp.$$" # the tar member is world-writable
    mv -f "$dir/cranium.raw.tmp.$$" "$dir/cranium.raw"
    echo "wrote $dir/cranium.raw ($got bytes, ${sx}x${sy}x${sz} $type $endian)"
    cranium_header "$sx" "$sy" "$sz" "$type" "$endian" "$bpv" "$spx" "$spy" "$spz" "$(basename "$deb")"
}

# The detached NRRD header of the Cranium matrix, written only when it differs from the one in
# DIR (a dataset built from it stays current). Orientation: InVesalius keeps each axial slice
# with its rows bottom-up (VTK's image order), so the matrix's y runs from the back of the head to
# the face; x runs to the patient's left and z upwards, as in the DICOM series. In LPS that is
# x = L, y = A, z = S: a left-handed frame, which the viewers show mirrored, as they must.
cranium_header() {
    local sx=$1 sy=$2 sz=$3 type=$4 endian=$5 bpv=$6 spx=$7 spy=$8 spz=$9 source=${10}
    {
        echo "NRRD0004"
        echo "# Cranium head CT, from Debian's invesalius-examples (${source:-invesalius-examples})"
        echo "type: $type"
        echo "dimension: 3"
        echo "sizes: $sx $sy $sz"
        echo "space: left-posterior-superior"
        echo "space directions: ($spx,0,0) (0,-$spy,0) (0,0,$spz)"
        echo "kinds: domain domain domain"
        [ "$bpv" -gt 1 ] && echo "endian: $endian"
        echo "encoding: raw"
        echo "data file: cranium.raw"
        echo "svr_unit:=HU"
        echo "svr_name:=Cranium"
        echo "# svr_spacings: $spx $spy $spz"
    } >"$dir/cranium.nhdr.tmp.$$"
    if [ -f "$dir/cranium.nhdr" ] && cmp -s "$dir/cranium.nhdr.tmp.$$" "$dir/cranium.nhdr"; then
        rm -f "$dir/cranium.nhdr.tmp.$$"
        echo "kept  $dir/cranium.nhdr (already there)"
        return
    fi
    mv -f "$dir/cranium.nhdr.tmp.$$" "$dir/cranium.nhdr"
    echo "wrote $dir/cranium.nhdr (spacing $spx x $spy x $spz mm, orientation LAS)"
}

# --- Colin27 T1 and the AAL atlas (+ names and colours, read as X.nii.txt / X.nii.lut siblings).
mricron() {
    local deb
    deb=$(deb_of mricron-data)
    mkdir -p "$tmp/mricron"
    dpkg-deb -x "$deb" "$tmp/mricron"
    local name
    for name in ch2.nii.gz aal.nii.gz aal.nii.txt aal.nii.lut; do
        install_file "$tmp/mricron/$(member "$deb" "$name")" "$name"
    done
}

cranium
mricron
