// The metadata record: every field survives JSON and the record; malformed input, another
// format version and a damaged checksum are errors that say so.
#include <gtest/gtest.h>

#include "store/store_format.h"
#include "store_test_util.h"

namespace svr::test {
namespace {

DatasetMetadata fullMetadata() {
    VolumeInfo v = makeVolume({181, 217, 33}, 16);
    v.origin = {-90.5, 126.25, -72.0};
    v.directions = {{{0.0, -1.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}}};
    v.sourceOrder = ByteOrder::Big;
    v.kind = VolumeKind::Label;
    v.sourceType = VoxelType::Float32;
    v.mapping = {0.1234567890123, -1024.000001, "HU"};
    v.labels = {{1, "Precentral_L", {{255, 0, 10, 255}}}, {65535, "ünïcode \"quoted\"", {{1, 2, 3, 4}}}};
    DatasetMetadata m = makeMetadata(v, 16);
    m.histogram.clear();
    for (std::uint64_t i = 0; i < 256; ++i) m.histogram.push_back(i * i * 1000003ull + (1ull << 40));
    m.minStored = 3;
    m.maxStored = 60000;
    for (int l = 0; l < m.geometry.levelCount; ++l) {
        LevelSummary s;
        s.bricks = 1000 + l;
        s.uniformBricks = 7 * l;
        s.splitFraction = 0.1 / (l + 1);
        s.storedBytes = {{1ull << 33, 12345, std::uint64_t(l)}};
        m.levels.push_back(s);
    }
    m.build = {{"threshold", 10.5}, {"threads", 16}, {"timings", {{"fit", 1.25}}}, {"input", "ch2.nii.gz"}};
    return m;
}

void expectSame(const DatasetMetadata& a, const DatasetMetadata& b) {
    EXPECT_EQ(a.formatVersion, b.formatVersion);
    EXPECT_EQ(a.volume.dims, b.volume.dims);
    EXPECT_EQ(a.volume.spacing, b.volume.spacing);
    EXPECT_EQ(a.volume.origin, b.volume.origin);
    EXPECT_EQ(a.volume.directions, b.volume.directions);
    EXPECT_EQ(a.volume.sourceType, b.volume.sourceType);
    EXPECT_EQ(a.volume.sourceOrder, b.volume.sourceOrder);
    EXPECT_EQ(a.volume.kind, b.volume.kind);
    EXPECT_EQ(a.volume.storedBits, b.volume.storedBits);
    EXPECT_EQ(a.volume.mapping.slope, b.volume.mapping.slope);
    EXPECT_EQ(a.volume.mapping.intercept, b.volume.mapping.intercept);
    EXPECT_EQ(a.volume.mapping.unit, b.volume.mapping.unit);
    ASSERT_EQ(a.volume.labels.size(), b.volume.labels.size());
    for (std::size_t i = 0; i < a.volume.labels.size(); ++i) {
        EXPECT_EQ(a.volume.labels[i].value, b.volume.labels[i].value);
        EXPECT_EQ(a.volume.labels[i].name, b.volume.labels[i].name);
        EXPECT_EQ(a.volume.labels[i].rgba, b.volume.labels[i].rgba);
    }
    EXPECT_EQ(a.volume.name, b.volume.name);
    EXPECT_EQ(a.geometry.brickEdge, b.geometry.brickEdge);
    EXPECT_EQ(a.geometry.levelCount, b.geometry.levelCount);
    EXPECT_EQ(a.geometry.voxels, b.geometry.voxels);
    EXPECT_EQ(a.geometry.bricks, b.geometry.bricks);
    EXPECT_EQ(a.histogram, b.histogram);
    EXPECT_EQ(a.minStored, b.minStored);
    EXPECT_EQ(a.maxStored, b.maxStored);
    ASSERT_EQ(a.levels.size(), b.levels.size());
    for (std::size_t i = 0; i < a.levels.size(); ++i) {
        EXPECT_EQ(a.levels[i].bricks, b.levels[i].bricks);
        EXPECT_EQ(a.levels[i].uniformBricks, b.levels[i].uniformBricks);
        EXPECT_EQ(a.levels[i].splitFraction, b.levels[i].splitFraction);
        EXPECT_EQ(a.levels[i].storedBytes, b.levels[i].storedBytes);
    }
    EXPECT_EQ(a.build, b.build);
}

TEST(Metadata, JsonRoundTripKeepsEveryField) {
    DatasetMetadata m = fullMetadata();
    std::string text = m.toJson().dump();
    expectSame(m, DatasetMetadata::fromJson(nlohmann::json::parse(text)));
}

TEST(Metadata, RecordRoundTrip) {
    DatasetMetadata m = fullMetadata();
    store::Bytes r = store::encodeMetadataRecord(m);
    expectSame(m, store::decodeMetadataRecord(r.data(), r.size()));
}

TEST(Metadata, MalformedJsonIsAnError) {
    nlohmann::json good = fullMetadata().toJson();
    auto broken = [&](auto edit) {
        nlohmann::json j = good;
        edit(j);
        return j;
    };
    EXPECT_THROW(DatasetMetadata::fromJson(nlohmann::json::array()), Error);
    EXPECT_THROW(DatasetMetadata::fromJson(broken([](auto& j) { j.erase("volume"); })), Error);
    EXPECT_THROW(DatasetMetadata::fromJson(broken([](auto& j) { j["volume"]["dims"][0] = -4; })), Error);
    EXPECT_THROW(DatasetMetadata::fromJson(broken([](auto& j) { j["histogram"][0] = -1; })), Error);
    EXPECT_THROW(DatasetMetadata::fromJson(broken([](auto& j) { j["volume"]["storedBits"] = 12; })), Error);
    EXPECT_THROW(DatasetMetadata::fromJson(broken([](auto& j) { j["volume"]["spacing"][1] = "x"; })), Error);
    EXPECT_THROW(DatasetMetadata::fromJson(broken([](auto& j) { j["volume"]["labels"][0]["rgba"][0] = 256; })), Error);
    EXPECT_THROW(DatasetMetadata::fromJson(broken([](auto& j) { j["geometry"]["levelCount"] = 99; })), Error);
    EXPECT_THROW(DatasetMetadata::fromJson(broken([](auto& j) {
                     j["maxStored"] = std::numeric_limits<std::uint64_t>::max();
                 })),
                 Error);
    EXPECT_THROW(DatasetMetadata::fromJson(broken([](auto& j) { j["volume"]["sourceType"] = "int128"; })), Error);
}

TEST(Metadata, OtherVersionIsNamed) {
    store::Bytes r = store::encodeMetadataRecord(fullMetadata(), 7);
    try {
        store::decodeMetadataRecord(r.data(), r.size());
        FAIL() << "no error";
    } catch (const store::FormatError& e) {
        std::string what = e.what();
        EXPECT_NE(what.find("version 7"), std::string::npos) << what;
        EXPECT_NE(what.find("version " + std::to_string(kFormatVersion)), std::string::npos) << what;
    }
}

TEST(Metadata, DamagedRecordIsAChecksumError) {
    store::Bytes r = store::encodeMetadataRecord(fullMetadata());
    for (std::size_t at : {std::size_t(12), std::size_t(25), r.size() / 2, r.size() - 1}) {
        store::Bytes d = r;
        d[at] ^= 0x20;
        try {
            store::decodeMetadataRecord(d.data(), d.size());
            FAIL() << "no error at " << at;
        } catch (const store::FormatError& e) {
            EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
        }
    }
    EXPECT_THROW(store::decodeMetadataRecord(r.data(), r.size() - 1), store::FormatError);
}

TEST(Metadata, NodeIndexRecordRoundTripAndDamage) {
    std::vector<NodeInfo> nodes(2 * 3 * 4);
    for (std::size_t i = 0; i < nodes.size(); ++i)
        if (i % 5 != 0) nodes[i] = {std::uint16_t(i), std::uint16_t(i * 100), std::uint8_t(1 | (i % 2) * 2), std::uint8_t(i)};
    store::Bytes r = store::encodeNodeIndexRecord(Method::Linear, 2, {2, 3, 4}, nodes);
    auto back = store::decodeNodeIndexRecord(r.data(), r.size(), Method::Linear, 2, {2, 3, 4});
    ASSERT_EQ(back.size(), nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        EXPECT_EQ(back[i].minValue, nodes[i].minValue);
        EXPECT_EQ(back[i].maxValue, nodes[i].maxValue);
        EXPECT_EQ(back[i].flags, nodes[i].flags);
        EXPECT_EQ(back[i].splitPercent, nodes[i].splitPercent);
    }
    EXPECT_THROW(store::decodeNodeIndexRecord(r.data(), r.size(), Method::Linear, 1, {2, 3, 4}), store::FormatError);
    EXPECT_THROW(store::decodeNodeIndexRecord(r.data(), r.size(), Method::Linear, 2, {2, 3, 5}), store::FormatError);
    for (std::size_t at = 0; at < r.size(); ++at) {
        store::Bytes d = r;
        d[at] ^= 0x01;
        EXPECT_THROW(store::decodeNodeIndexRecord(d.data(), d.size(), Method::Linear, 2, {2, 3, 4}), store::FormatError);
    }
}

} // namespace
} // namespace svr::test
