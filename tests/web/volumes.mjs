// The two volumes the viewer tests write themselves (Node only, no packages): an oriented uint8
// NRRD whose axes are not the LPS axes, and a uint16 NIfTI-1 label volume with 725 named labels.
import { writeFileSync } from 'node:fs';

// ---- oriented: a NRRD whose index axes point to patient Right, Superior and Posterior ----
//
// A proper rotation (det +1), so the picture of a correct viewer is not mirrored; with an
// identity header assumed instead, every anatomical view below comes out wrong (L/R, A/P and
// the up direction all differ from the index axes).
export const ORIENTED = {
    dims: [64, 48, 56],
    spacing: [1.0, 1.5, 1.25],
    // rows: the LPS direction of index axes 0, 1, 2 (what GET /api/v1/datasets/NAME must report)
    directions: [
        [-1, 0, 0], // axis 0 -> patient Right
        [0, 0, 1], //  axis 1 -> patient Superior
        [0, 1, 0], //  axis 2 -> patient Posterior
    ],
    background: 16,
    // In the volume frame (mm, the volume spans [0, dims x spacing], voxel centres at (i+0.5)s).
    // bright: on the patient's LEFT (low axis 0) and SUPERIOR (high axis 1), centred in A-P.
    bright: { centre: [16, 54, 35], radius: 6, value: 255 },
    // medium: ANTERIOR (low axis 2), centred in L-R and S-I.
    medium: { centre: [32, 36, 15.5], radius: 10, value: 120 },
};

// ---- mirrored: the same scene in a left-handed frame (det -1, as many NIfTI files are) ----
//
// Axis 0 points to patient Left instead of Right, so the bright blob (patient left) sits at high
// axis 0. No camera turns a mirror image the right way round: a viewer that draws this frame
// unmirrored shows every anatomical view left for right.
export const MIRRORED = {
    ...ORIENTED,
    directions: [
        [1, 0, 0], //  axis 0 -> patient Left
        [0, 0, 1], //  axis 1 -> patient Superior
        [0, 1, 0], //  axis 2 -> patient Posterior
    ],
    bright: { ...ORIENTED.bright, centre: [48, 54, 35] },
};

export function writeOrientedNrrd(path, o = ORIENTED) {
    const [nx, ny, nz] = o.dims;
    const data = Buffer.alloc(nx * ny * nz, o.background);
    const inside = (b, p) => Math.hypot(p[0] - b.centre[0], p[1] - b.centre[1], p[2] - b.centre[2]) <= b.radius;
    for (let k = 0; k < nz; ++k)
        for (let j = 0; j < ny; ++j)
            for (let i = 0; i < nx; ++i) {
                const p = [(i + 0.5) * o.spacing[0], (j + 0.5) * o.spacing[1], (k + 0.5) * o.spacing[2]];
                const at = i + nx * (j + ny * k);
                if (inside(o.bright, p)) data[at] = o.bright.value;
                else if (inside(o.medium, p)) data[at] = o.medium.value;
            }
    const vec = (d, s) => `(${d.map((x) => x * s).join(',')})`;
    const header = [
        'NRRD0004',
        `# svr viewer tests: index axes in LPS ${JSON.stringify(o.directions)}`,
        'type: uint8',
        'dimension: 3',
        'space: left-posterior-superior',
        `sizes: ${nx} ${ny} ${nz}`,
        `space directions: ${o.directions.map((d, a) => vec(d, o.spacing[a])).join(' ')}`,
        'kinds: domain domain domain',
        'encoding: raw',
        'space origin: (10,-20,30)',
        '',
        '',
    ].join('\n');
    writeFileSync(path, Buffer.concat([Buffer.from(header, 'latin1'), data]));
}

// ---- labels725: a uint16 NIfTI-1 with labels 1..725 in small cubes, and its name file ----

const STRUCTURES = [
    'Hippocampus', 'Putamen', 'Caudate', 'Thalamus', 'Amygdala', 'Pallidum', 'Insula',
    'Precuneus', 'Cuneus', 'Lingual', 'Fusiform', 'Angular', 'SupraMarginal', 'Precentral',
    'Postcentral', 'Paracentral_Lobule', 'Calcarine', 'Olfactory', 'Rectus', 'Cingulum_Ant',
    'Cingulum_Mid', 'Cingulum_Post', 'Frontal_Sup', 'Frontal_Mid', 'Frontal_Inf_Oper',
    'Temporal_Sup', 'Temporal_Mid', 'Temporal_Pole_Sup', 'Occipital_Sup', 'Parietal_Inf',
    'Heschl', 'Cerebellum_Crus1', 'Vermis_4_5',
];

export const LABELS = {
    count: 725,
    dims: [40, 40, 32],
    spacing: [1.0, 1.0, 1.2],
    cell: 4, // each label fills a 3x3x3 cube in a 4x4x4 cell; the rest is 0
};

// MRIcron/AAL names are one token ("index name [more columns]"): the reader keeps the first word,
// so the names use underscores, as AAL's do ("Precentral_L").
export function labelName(value) {
    const side = value % 2 ? 'Left' : 'Right';
    const structure = STRUCTURES[Math.floor((value - 1) / 2) % STRUCTURES.length];
    return `${side}_${structure}_${value}`;
}

export function labelNames() {
    const names = [];
    for (let v = 1; v <= LABELS.count; ++v) names.push({ value: v, name: labelName(v) });
    return names;
}

export function writeLabelNifti(path) {
    const [nx, ny, nz] = LABELS.dims;
    const c = LABELS.cell;
    const cells = [nx / c, ny / c, nz / c];
    if (cells[0] * cells[1] * cells[2] < LABELS.count) throw new Error('labels725: too few cells');
    const voxels = new Uint16Array(nx * ny * nz);
    for (let v = 1; v <= LABELS.count; ++v) {
        const n = v - 1;
        const ci = n % cells[0], cj = Math.floor(n / cells[0]) % cells[1], ck = Math.floor(n / (cells[0] * cells[1]));
        for (let k = 0; k < c - 1; ++k)
            for (let j = 0; j < c - 1; ++j)
                for (let i = 0; i < c - 1; ++i)
                    voxels[ci * c + i + nx * (cj * c + j + ny * (ck * c + k))] = v;
    }
    const header = new ArrayBuffer(352); // 348 bytes of header + 4 of (empty) extension flag
    const h = new DataView(header);
    const le = true;
    h.setInt32(0, 348, le); // sizeof_hdr
    const dim = [3, nx, ny, nz, 1, 1, 1, 1];
    dim.forEach((d, i) => h.setInt16(40 + 2 * i, d, le));
    h.setInt16(70, 512, le); // datatype: uint16
    h.setInt16(72, 16, le); // bitpix
    const pixdim = [1, ...LABELS.spacing, 0, 0, 0, 0]; // pixdim[0] = qfac
    pixdim.forEach((p, i) => h.setFloat32(76 + 4 * i, p, le));
    h.setFloat32(108, 352, le); // vox_offset
    h.setFloat32(112, 0, le); // scl_slope 0: no scaling
    h.setUint8(123, 2); // xyzt_units: millimetres
    const descrip = 'svr viewer tests: 725 labels';
    for (let i = 0; i < descrip.length; ++i) h.setUint8(148 + i, descrip.charCodeAt(i));
    h.setInt16(252, 0, le); // qform_code: none
    h.setInt16(254, 1, le); // sform_code: scanner
    const [sx, sy, sz] = LABELS.spacing;
    const srow = [[sx, 0, 0, -20], [0, sy, 0, -20], [0, 0, sz, -19.2]]; // RAS
    srow.forEach((row, r) => row.forEach((x, col) => h.setFloat32(280 + 16 * r + 4 * col, x, le)));
    'n+1\0'.split('').forEach((ch, i) => h.setUint8(344 + i, ch.charCodeAt(0)));
    const data = Buffer.from(voxels.buffer, voxels.byteOffset, voxels.byteLength); // little-endian host
    writeFileSync(path, Buffer.concat([Buffer.from(header), data]));
    const txt = labelNames().map(({ value, name }) => `${value} ${name} ${7000 + value}`).join('\n') + '\n';
    writeFileSync(path + '.txt', txt);
}
