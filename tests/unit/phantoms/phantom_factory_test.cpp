#include "phantoms/phantom.h"

#include <gtest/gtest.h>

#include <set>

#include "core/error.h"

namespace svr {

namespace {

std::string errorOf(const std::string& spec) {
    try {
        makePhantomFromSpec(spec);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(PhantomFactory, EveryNameMakesItsKind) {
    for (const std::string& name : phantomNames()) {
        PhantomPtr p = createPhantom(name, {20, 18, 16});
        EXPECT_EQ(p->kindName(), name);
        EXPECT_EQ(p->info().dims, (std::array<std::int64_t, 3>{20, 18, 16}));
        EXPECT_EQ(p->info().storedBits, 8);
        EXPECT_EQ(p->info().sourceType, VoxelType::UInt8);
        EXPECT_EQ(p->sourceBytes(), 20u * 18u * 16u);
        EXPECT_TRUE(p->hasTruth());
        EXPECT_NO_THROW(validate(p->info(), name));
    }
    EXPECT_EQ(createPhantom("statues", {8, 8, 8})->kindName(), "labels");
}

TEST(PhantomFactory, CtMapsToHounsfield) {
    PhantomPtr ct = createPhantom("ct", {16, 16, 16});
    const VolumeInfo& info = ct->info();
    EXPECT_EQ(info.kind, VolumeKind::Scalar);
    EXPECT_EQ(info.mapping.unit, "HU");
    EXPECT_DOUBLE_EQ(info.mapping.toReal(0), -1024);
    EXPECT_DOUBLE_EQ(info.mapping.toReal(64), 0); // water
}

TEST(PhantomFactory, LabelsHaveNamesAndColours) {
    PhantomPtr labels = createPhantom("labels", {16, 16, 16});
    const VolumeInfo& info = labels->info();
    EXPECT_EQ(info.kind, VolumeKind::Label);
    ASSERT_GE(info.labels.size(), 12u);
    ASSERT_LT(info.labels.size(), 256u);
    std::set<std::string> names;
    for (std::size_t i = 0; i < info.labels.size(); ++i) {
        EXPECT_EQ(info.labels[i].value, i + 1) << "labels are 1..N";
        EXPECT_FALSE(info.labels[i].name.empty());
        names.insert(info.labels[i].name);
    }
    EXPECT_EQ(names.size(), info.labels.size()) << "names are distinct";
}

TEST(PhantomFactory, SpecsParse) {
    EXPECT_TRUE(isPhantomSpec("phantom:ct:8x8x8"));
    EXPECT_TRUE(isPhantomSpec("phantom:"));
    EXPECT_FALSE(isPhantomSpec("ct.nrrd"));
    EXPECT_FALSE(isPhantomSpec("data/phantom:ct"));

    PhantomPtr p = createPhantomFromSpec("phantom:ct:32x24x16");
    EXPECT_EQ(p->kindName(), "ct");
    EXPECT_EQ(p->info().dims, (std::array<std::int64_t, 3>{32, 24, 16}));
    EXPECT_EQ(p->seed(), 1u);
    EXPECT_EQ(createPhantomFromSpec("phantom:shells:8x8x8:42")->seed(), 42u);
    VolumeSourcePtr source = makePhantomFromSpec("phantom:labels:8x9x10");
    EXPECT_EQ(source->info().dims[2], 10);
}

TEST(PhantomFactory, BadSpecsAreClearErrors) {
    for (const char* bad :
         {"phantom:", "phantom:ct", "phantom:ct:8x8", "phantom:ct:0x8x8", "phantom:ct:8x8x8:-1",
          "phantom:ct:8x8x8:abc", "phantom:ct:8x8x8:1:2", "phantom:ct:axbxc",
          "phantom:ct:70000x8x8", "phantom:foo:8x8x8", "ct.nrrd"}) {
        std::string message = errorOf(bad);
        EXPECT_FALSE(message.empty()) << bad << " was accepted";
        EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    }
    std::string unknown = errorOf("phantom:foo:8x8x8");
    for (const char* name : {"'foo'", "ct", "labels", "sheets", "shells"})
        EXPECT_NE(unknown.find(name), std::string::npos) << unknown;
    EXPECT_NE(errorOf("phantom:ct:8x8").find("phantom:ct:8x8"), std::string::npos);
    EXPECT_THROW(createPhantom("ct", {8, -1, 8}), Error);
    EXPECT_THROW(createPhantom("CT", {8, 8, 8}), Error);
}

} // namespace svr
