// Views named by anatomy, from the dataset's directions: where the eye goes and which way is up
// for an LPS volume, for one whose rows run to the front (LAS, left-handed: mirrored) and for an
// oblique one; names parsed, bad ones refused; a broken matrix counts as the identity.
#include "render/patient_view.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "render/renderer.h"

namespace svr {
namespace {

VolumeInfo cube(std::array<std::array<double, 3>, 3> directions) {
    VolumeInfo v;
    v.dims = {100, 100, 100};
    v.spacing = {1.0, 1.0, 1.0};
    v.directions = directions;
    return v;
}

Vec3 eyeDirection(const View& view) { return normalize(view.camera.position - view.camera.focalPoint); }

void expectNear(Vec3 a, Vec3 b, const char* what) {
    EXPECT_NEAR(a.x, b.x, 1e-5f) << what;
    EXPECT_NEAR(a.y, b.y, 1e-5f) << what;
    EXPECT_NEAR(a.z, b.z, 1e-5f) << what;
}

TEST(PatientView, LpsVolumeIsSeenFromTheNamedSide) {
    VolumeInfo v = cube({{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}});
    EXPECT_FALSE(isMirrored(v));
    EXPECT_EQ(orientationCode(v), "LPS");
    View a = patientView(v, PatientView::Anterior);
    expectNear(eyeDirection(a), Vec3(0, -1, 0), "anterior: the eye in front (-y is anterior)");
    expectNear(a.camera.viewUp, Vec3(0, 0, 1), "superior up");
    expectNear(a.camera.focalPoint, Vec3(50, 50, 50), "looking at the centre");
    expectNear(eyeDirection(patientView(v, PatientView::Left)), Vec3(1, 0, 0), "left");
    expectNear(eyeDirection(patientView(v, PatientView::Right)), Vec3(-1, 0, 0), "right");
    View s = patientView(v, PatientView::Superior);
    expectNear(eyeDirection(s), Vec3(0, 0, 1), "superior");
    expectNear(s.camera.viewUp, Vec3(0, -1, 0), "anterior up");
    expectNear(eyeDirection(patientView(v, PatientView::Inferior)), Vec3(0, 0, -1), "inferior");
    expectNear(eyeDirection(patientView(v, PatientView::Posterior)), Vec3(0, 1, 0), "posterior");
    // The default view is the anterior one.
    expectNear(eyeDirection(defaultView(v)), Vec3(0, -1, 0), "default");
}

TEST(PatientView, RowsRunningToTheFrontPutTheFaceAtPlusYAndMirror) {
    // y points anterior (rows stored bottom-up): LAS, a left-handed frame.
    VolumeInfo v = cube({{{{1, 0, 0}}, {{0, -1, 0}}, {{0, 0, 1}}}});
    EXPECT_TRUE(isMirrored(v));
    EXPECT_EQ(orientationCode(v), "LAS");
    expectNear(eyeDirection(patientView(v, PatientView::Anterior)), Vec3(0, 1, 0), "anterior");
    expectNear(patientView(v, PatientView::Superior).camera.viewUp, Vec3(0, 1, 0), "anterior up");
}

TEST(PatientView, ObliqueDirectionsAreInverted) {
    // Volume x runs to the patient's left and up at 45 degrees, y posterior, z along the rest.
    const double r = std::sqrt(0.5);
    VolumeInfo v = cube({{{{r, 0, r}}, {{0, 1, 0}}, {{-r, 0, r}}}});
    EXPECT_FALSE(isMirrored(v));
    // Superior (0, 0, 1) = r * x + r * z in volume axes.
    expectNear(patientToVolume(v, Vec3(0, 0, 1)), normalize(Vec3(1, 0, 1)), "superior");
    expectNear(patientToVolume(v, Vec3(1, 0, 0)), normalize(Vec3(1, 0, -1)), "left");
}

TEST(PatientView, ABrokenMatrixCountsAsTheIdentity) {
    VolumeInfo v = cube({{{{1, 0, 0}}, {{1, 0, 0}}, {{0, 0, 1}}}});
    EXPECT_FALSE(isMirrored(v));
    EXPECT_EQ(orientationCode(v), "LPS");
    expectNear(patientToVolume(v, Vec3(0, -1, 0)), Vec3(0, -1, 0), "anterior");
}

TEST(PatientView, NamesAndLetters) {
    EXPECT_EQ(parsePatientView("anterior"), PatientView::Anterior);
    EXPECT_EQ(parsePatientView("Superior"), PatientView::Superior);
    EXPECT_EQ(parsePatientView("L"), PatientView::Left);
    EXPECT_STREQ(toString(PatientView::Inferior), "inferior");
    try {
        parsePatientView("front");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("anterior, posterior"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace svr
