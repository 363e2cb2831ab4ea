// Views named by the patient's anatomy, as in 3D Slicer: anterior looks at the face with
// superior up, superior looks down on the head with anterior up, and so on. Rendering happens in
// the volume's own frame (volume_info.h); the dataset's `directions` (rows: the scanner-frame
// LPS direction of volume axes x, y, z) say where the patient's directions lie in it. A
// left-handed frame (det(directions) < 0) makes every volume-frame picture the patient's mirror
// image, which no camera turns round: the clients draw such frames flipped left-right, and
// svr-render writes them flipped (isMirrored).
#pragma once

#include <string>

#include "core/vec.h"
#include "volume/volume_info.h"

namespace svr {

struct View;

enum class PatientView { Anterior, Posterior, Left, Right, Superior, Inferior };

// "anterior", "posterior", "left", "right", "superior", "inferior" (also A P L R S I);
// svr::Error naming them otherwise.
PatientView parsePatientView(const std::string& name);
const char* toString(PatientView view);

// The volume-frame unit direction of patient direction `lps` (L = +x, P = +y, S = +z of LPS).
// Directions that are not a basis (a damaged header) count as the identity.
Vec3 patientToVolume(const VolumeInfo& volume, Vec3 lps);

// Where volume axes x, y, z point, as three letters of the patient direction nearest to each
// (L R P A S I): "LPS" for the identity, "LAS" for a volume whose rows run to the front.
std::string orientationCode(const VolumeInfo& volume);

// Whether the scanner frame is left-handed, so that volume-frame pictures are mirror images.
bool isMirrored(const VolumeInfo& volume);

// The whole volume seen from `view`, looking at its centre, at `distanceScale` times the
// distance at which its bounding sphere fills the 30-degree field of view; the transfer
// function is the first preset that suits the volume (presets.h fittingPresets).
View patientView(const VolumeInfo& volume, PatientView view, float distanceScale = 1.f);

} // namespace svr
