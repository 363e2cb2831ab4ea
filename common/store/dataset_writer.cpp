// DatasetWriter: builds bricks.db in `<dir>.tmp-<pid>`, verifies it, fsyncs it and installs it.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <cstring>
#include <future>
#include <optional>
#include <set>
#include <unordered_map>

#include <db.h>
#include <fcntl.h>
#include <pthread.h>
#include <unistd.h>

#include "core/hash.h"
#include "store/bdb_database.h"
#include "store/brick_codec.h"
#include "store/brick_store.h"
#include "store/dataset_dir.h"
#include "store/store_format.h"

namespace svr {

using namespace store;

namespace {

// Temporary folders of writers alive in this process (they all share one pid).
std::mutex gActiveMutex;
std::set<std::string> gActive;

// What the read-back compares a brick record with: its length and a 64-bit hash of all its
// bytes (core/hash.h; zlib's crc32 here was 2 % of a build, half of it in the commit).
struct RecordPrint {
    std::size_t size = 0;
    std::uint64_t hash = 0;
    bool operator==(const RecordPrint& o) const { return size == o.size && hash == o.hash; }
};

RecordPrint printOf(const std::uint8_t* data, std::size_t size) { return {size, hashBytes(data, size)}; }

struct WrittenBrick {
    std::uint64_t key;
    NodeInfo node;
    RecordPrint print;
    bool hasRecord; // false: a node of linear level 0, which has no brick records
};

struct LevelCounts {
    std::int64_t bricks = 0, uniform = 0;
    std::uint64_t bytes = 0;
};

bool sameNode(const NodeInfo& a, const NodeInfo& b) {
    return a.flags == b.flags && a.minValue == b.minValue && a.maxValue == b.maxValue &&
           a.splitPercent == b.splitPercent;
}

} // namespace

struct DatasetWriter::Impl {
    fs::path dir, tmp;
    std::string name;    // as given, for messages
    std::string tmpName; // tmp as text
    WriterOptions options;
    std::unique_ptr<BdbDatabase> db;

    std::mutex mutex; // the database handle (single writer) and everything below
    std::vector<WrittenBrick> nodes;
    std::set<int> edges;
    LevelCounts counts[kMethodCount][kMaxLevels];
    std::atomic<std::uint64_t> bytes{0}, bricks{0};
    double storing = 0.0; // seconds puts held the lock
    bool done = false; // committed, or commit failed
    int writeBack = -1;            // read-only descriptor of bricks.db (startWriteBack)
    std::uint64_t writeBackAt = 0; // bytes put when write-back was last started
    static constexpr std::uint64_t kWriteBackBytes = 16ull << 20;
    // The trickle thread (startTrickle): writes dirty pages out beside the puts.
    std::thread trickler;
    std::mutex trickleMutex;
    std::condition_variable trickleWake;
    bool trickleStop = false;
    bool trickleAsked = false;    // puts have dirtied another kTrickleBytes
    std::uint64_t trickleAt = 0;  // bytes put when the trickle thread was last asked
    static constexpr int kCleanPercent = 50;
    static constexpr std::uint64_t kTrickleBytes = 1ull << 20;

    ~Impl() { stopTrickle(); } // before the database it writes from goes

    [[noreturn]] void fail(const std::string& message) const { throw Error(name + ": " + message); }

    void start(bool overwrite) {
        if (dir.filename().empty() || dir.filename() == "." || dir.filename() == "..")
            fail("not a usable dataset folder name");
        fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
        std::error_code ec;
        if (!fs::is_directory(parent, ec)) fail("the parent folder does not exist");
        cleanStaleFolders(dir);
        if (fs::exists(dir, ec)) {
            if (!overwrite) fail("already exists (rebuild with overwrite to replace it)");
            const bool dataset = fs::is_regular_file(dir / kDatabaseFile, ec);
            const bool empty = fs::is_directory(dir, ec) && fs::is_empty(dir, ec);
            if (!dataset && !empty)
                fail("exists and is not an svr dataset; refusing to replace it");
        }
        tmp = temporaryPath(dir, long(::getpid()));
        tmpName = tmp.string();
        {
            std::lock_guard<std::mutex> lock(gActiveMutex);
            if (!gActive.insert(tmp.string()).second)
                fail("another build of this dataset is running in this process");
        }
        removeTree(tmp); // a leftover of an earlier writer of this process
        if (!fs::create_directory(tmp, ec)) fail("cannot create " + tmp.string() + ": " + ec.message());
        try {
            db = std::make_unique<BdbDatabase>(tmp, BdbDatabase::Mode::Create, options.dbCacheBytes,
                                               options.pageSize);
        } catch (const BdbError& e) {
            fail(e.what());
        }
        // Our own descriptor of the file, only to start its write-back early (below).
        writeBack = ::open((tmp / kDatabaseFile).c_str(), O_RDONLY | O_CLOEXEC);
        if (options.trickle) startTrickle();
    }

    // A put that finds the cache full of dirty pages writes one out first, checksum and all,
    // while holding the writer's lock; with many threads encoding, those puts were the build's
    // serial part. This thread keeps half the cache clean instead, woken by the puts after each
    // kTrickleBytes (askTrickle). A failed write stops it: the puts' own writes and the close
    // then report the error.
    void startTrickle() {
        trickler = std::thread([this] {
            pthread_setname_np(pthread_self(), "svr-trickle");
            std::unique_lock<std::mutex> lock(trickleMutex);
            for (;;) {
                trickleWake.wait(lock, [this] { return trickleStop || trickleAsked; });
                if (trickleStop) return;
                trickleAsked = false;
                lock.unlock();
                int written = 0;
                const int rc = db->trickle(kCleanPercent, written);
                lock.lock();
                if (rc != 0) return;
            }
        });
    }

    // Called by put() with the writer's lock held.
    void askTrickle() {
        if (!trickler.joinable() || bytes - trickleAt < kTrickleBytes) return;
        trickleAt = bytes;
        {
            std::lock_guard<std::mutex> lock(trickleMutex);
            trickleAsked = true;
        }
        trickleWake.notify_one();
    }

    void stopTrickle() noexcept {
        if (!trickler.joinable()) return;
        {
            std::lock_guard<std::mutex> lock(trickleMutex);
            trickleStop = true;
        }
        trickleWake.notify_all();
        trickler.join();
    }

    // Starts the kernel writing the pages Berkeley DB has written so far (asynchronously):
    // otherwise the fsync at close waited for all of them at once (0.12 s of a 2 s build).
    void startWriteBack() {
        if (writeBack >= 0) ::sync_file_range(writeBack, 0, 0, SYNC_FILE_RANGE_WRITE);
    }

    void closeWriteBack() {
        if (writeBack >= 0) ::close(writeBack);
        writeBack = -1;
    }

    // A node of a level that has a node index but no brick records (linear level 0).
    void putNode(const BrickKey& key, const NodeInfo& node) {
        if (storedLevel(key.method, key.level) || !hasNodeIndex(key.method, key.level))
            fail("brick " + brickName(key) + ": only linear level 0 takes a node without a brick");
        if (!node.exists()) fail("brick " + brickName(key) + ": a node that does not exist");
        std::lock_guard<std::mutex> lock(mutex);
        if (done || !db) fail("putNode after commit");
        nodes.push_back({key.pack(), node, RecordPrint{}, false});
        ++counts[int(key.method)][key.level].bricks;
    }

    void put(const Brick& brick) {
        EncodedBrick e;
        try {
            e = encodeBrick(brick); // outside the lock: threads compress in parallel
        } catch (const Error& err) {
            fail(err.what());
        }
        const std::uint64_t packed = brick.key.pack();
        const RecordPrint print = printOf(e.record.data(), e.record.size());
        std::lock_guard<std::mutex> lock(mutex);
        const auto start = std::chrono::steady_clock::now();
        if (done || !db) fail("putBrick after commit");
        int rc = db->put(brickDbKey(brick.key), e.record.data(), e.record.size());
        if (rc == DB_KEYEXIST) fail("brick " + brickName(brick.key) + " written twice");
        if (rc != 0) fail("cannot write brick " + brickName(brick.key) + ": " + db->describe(rc));
        nodes.push_back({packed, e.node, print, true});
        edges.insert(brick.edge);
        LevelCounts& c = counts[int(brick.key.method)][brick.key.level];
        ++c.bricks;
        c.uniform += e.node.uniform() ? 1 : 0;
        c.bytes += e.record.size();
        bytes += e.record.size();
        if (bytes - writeBackAt >= kWriteBackBytes) {
            writeBackAt = bytes;
            startWriteBack();
        }
        askTrickle();
        ++bricks;
        storing += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    // Node index arrays of every stored (method, level), and the level summaries.
    std::vector<std::vector<NodeInfo>> buildIndex(DatasetMetadata& m) {
        const LevelGeometry& g = m.geometry;
        std::vector<std::vector<NodeInfo>> index(std::size_t(kMethodCount * g.levelCount));
        for (int mth = 0; mth < kMethodCount; ++mth)
            for (int l = 0; l < g.levelCount; ++l)
                index[std::size_t(mth * g.levelCount + l)].resize(std::size_t(g.brickCount(l)));
        for (const WrittenBrick& w : nodes) {
            const NodeInfo& info = w.node;
            BrickKey k = BrickKey::unpack(w.key);
            if (!g.contains(k.level, k.x, k.y, k.z))
                fail("brick " + brickName(k) + " lies outside the dataset's geometry");
            if (info.maxValue > m.volume.maxStored())
                fail("brick " + brickName(k) + " holds values above " +
                     std::to_string(m.volume.maxStored()) + " in a " +
                     std::to_string(m.volume.storedBits) + "-bit volume");
            const auto& b = g.bricks[k.level];
            index[std::size_t(int(k.method) * g.levelCount + k.level)]
                 [std::size_t((std::int64_t(k.z) * b[1] + k.y) * b[0] + k.x)] = info;
        }
        m.levels.resize(std::size_t(g.levelCount));
        for (int l = 0; l < g.levelCount; ++l) {
            LevelSummary& s = m.levels[std::size_t(l)];
            const LevelCounts& split = counts[int(l == 0 ? Method::Nearest : Method::Split)][l];
            s.bricks = 0;
            for (int mth = 0; mth < kMethodCount; ++mth) {
                s.bricks = std::max(s.bricks, counts[mth][l].bricks);
                s.storedBytes[std::size_t(mth)] = counts[mth][l].bytes;
            }
            s.uniformBricks = split.uniform;
        }
        return index;
    }

    // What one walk over part of the file found.
    struct WalkResult {
        std::size_t records = 0, bricks = 0, nodeRecords = 0;
        bool metaSeen = false;
        std::string problem;
        int rc = 0;
    };

    // Reads the whole file back (Berkeley DB checks every page's checksum) with
    // WriterOptions::verifyThreads cursors in parallel, each over a share of the keys: every
    // brick record must be byte for byte the record written (its length and a hash of all its
    // bytes, taken at put), the node index and metadata must decode to what was written, and
    // nothing may be missing or extra. Decoding every brick again proved nothing more than the
    // byte comparison (the encoder's output is what the readers decode, and decodeBrick is
    // tested on its own) and cost a sixth of the build.
    void verify(const DatasetMetadata& m, const std::vector<std::vector<NodeInfo>>& index) {
        std::string why;
        if (options.structureCheck && BdbDatabase::verifyFile(tmp, why) != 0)
            fail("verification of bricks.db failed: " + why);
        BdbDatabase check(tmp, BdbDatabase::Mode::ReadOnly, options.dbCacheBytes);
        const LevelGeometry& g = m.geometry;
        std::unordered_map<std::uint64_t, RecordPrint> written;
        written.reserve(nodes.size());
        std::vector<std::uint64_t> keys;
        keys.reserve(nodes.size());
        for (const WrittenBrick& w : nodes) {
            if (!w.hasRecord) continue;
            written.emplace(w.key, w.print);
            keys.push_back(w.key);
        }
        // The walks' bounds: brick keys at equal steps (brick keys sort before the other
        // records, which the last walk reads). At least 64 records a walk.
        const std::size_t walks = std::max<std::size_t>(
            1, std::min<std::size_t>(std::max(1u, options.verifyThreads), keys.size() / 64 + 1));
        std::sort(keys.begin(), keys.end());
        std::vector<DbKey> bounds;
        for (std::size_t i = 1; i < walks; ++i)
            bounds.push_back(brickDbKey(BrickKey::unpack(keys[i * keys.size() / walks])));
        auto walk = [&](const DbKey* from, const DbKey* until) {
            WalkResult r;
            r.rc = check.forEach([&](const std::uint8_t* k, std::size_t ks, const std::uint8_t* v,
                                     std::size_t vs) {
                if (until && ks == until->size() && std::memcmp(k, until->data(), ks) >= 0) return false;
                ++r.records;
                try {
                    switch (classifyDbKey(k, ks)) {
                    case KeyKind::Brick: {
                        auto it = written.find(getBe64(k));
                        if (it == written.end()) throw FormatError("a brick that was never written");
                        if (!(printOf(v, vs) == it->second)) throw FormatError("differs from what was written");
                        ++r.bricks;
                        break;
                    }
                    case KeyKind::Metadata:
                        if (decodeMetadataRecord(v, vs).toJson() != m.toJson())
                            throw FormatError("metadata reads back differently");
                        r.metaSeen = true;
                        break;
                    case KeyKind::NodeIndex: {
                        auto mth = Method(k[6]);
                        int l = k[7];
                        if (l >= g.levelCount || !hasNodeIndex(mth, l)) throw FormatError("stray node index");
                        auto nodesRead = decodeNodeIndexRecord(v, vs, mth, l, g.bricks[l]);
                        const auto& want = index[std::size_t(int(mth) * g.levelCount + l)];
                        for (std::size_t i = 0; i < want.size(); ++i)
                            if (!sameNode(nodesRead[i], want[i])) throw FormatError("node index differs");
                        ++r.nodeRecords;
                        break;
                    }
                    case KeyKind::Unknown: throw FormatError("unknown key");
                    }
                } catch (const std::exception& e) {
                    r.problem = e.what();
                    return false;
                }
                return true;
            }, from);
            return r;
        };
        auto walkPart = [&](std::size_t i) {
            return walk(i == 0 ? nullptr : &bounds[i - 1], i + 1 < walks ? &bounds[i] : nullptr);
        };
        std::vector<std::future<WalkResult>> others;
        for (std::size_t i = 1; i < walks; ++i) others.push_back(std::async(std::launch::async, walkPart, i));
        std::vector<WalkResult> results{walkPart(0)};
        for (auto& other : others) results.push_back(other.get());
        std::size_t bricksSeen = 0, nodeRecords = 0;
        bool metaSeen = false;
        for (const WalkResult& r : results) {
            if (!r.problem.empty()) fail("verification failed: " + r.problem);
            if (r.rc != 0) fail("verification read failed: " + check.describe(r.rc));
            bricksSeen += r.bricks;
            nodeRecords += r.nodeRecords;
            metaSeen = metaSeen || r.metaSeen;
        }
        std::size_t wantNodes = 0;
        for (int mth = 0; mth < kMethodCount; ++mth)
            for (int l = 0; l < g.levelCount; ++l) wantNodes += hasNodeIndex(Method(mth), l) ? 1 : 0;
        // Brick keys are unique in the file and each seen one was written: equal counts mean
        // every brick written is there.
        if (!metaSeen || bricksSeen != written.size() || nodeRecords != wantNodes)
            fail("verification found " + std::to_string(bricksSeen) + " bricks of " +
                 std::to_string(written.size()) + " written");
    }

    void commit(DatasetMetadata m) {
        std::lock_guard<std::mutex> lock(mutex);
        if (done || !db) fail("commit called twice");
        done = true;
        m.formatVersion = kFormatVersion;
        validate(m.volume, name);
        if (!m.geometry.sameAs(makeLevelGeometry(m.volume.dims, m.geometry.brickEdge)))
            fail("metadata geometry does not match the volume's dimensions and brick edge");
        for (int edge : edges)
            if (edge != m.geometry.brickEdge)
                fail("bricks of edge " + std::to_string(edge) + " in a dataset of brick edge " +
                     std::to_string(m.geometry.brickEdge));
        std::vector<std::vector<NodeInfo>> index = buildIndex(m);
        const LevelGeometry& g = m.geometry;
        for (int mth = 0; mth < kMethodCount; ++mth) {
            for (int l = 0; l < g.levelCount; ++l) {
                if (!hasNodeIndex(Method(mth), l)) continue;
                Bytes rec = encodeNodeIndexRecord(Method(mth), l, g.bricks[l],
                                                  index[std::size_t(mth * g.levelCount + l)]);
                int rc = db->put(nodeIndexDbKey(Method(mth), l), rec.data(), rec.size());
                if (rc != 0) fail("cannot write the node index: " + db->describe(rc));
            }
        }
        Bytes meta = encodeMetadataRecord(m);
        int rc = db->put(metadataDbKey(), meta.data(), meta.size());
        if (rc != 0) fail("cannot write the metadata: " + db->describe(rc));
        stopTrickle();
        rc = db->close();
        db.reset();
        closeWriteBack();
        if (rc != 0) fail("cannot close bricks.db: " + BdbDatabase::errorText(rc));
        try {
            if (options.verify) verify(m, index);
        } catch (const BdbError& e) {
            fail(std::string("verification failed: ") + e.what());
        }
        fsyncTree(tmp);
        installDataset(tmp, dir);
        finish();
    }

    void finish() {
        std::lock_guard<std::mutex> lock(gActiveMutex);
        gActive.erase(tmp.string());
    }

    void abandon() noexcept {
        stopTrickle();
        try {
            if (db) db->close();
        } catch (...) {
        }
        closeWriteBack();
        db.reset();
        if (!tmp.empty()) {
            removeTree(tmp);
            finish();
        }
    }
};

DatasetWriter::DatasetWriter(const std::string& dir, bool overwrite)
    : DatasetWriter(dir, overwrite, WriterOptions{}) {}

DatasetWriter::DatasetWriter(const std::string& dir, bool overwrite, WriterOptions options)
    : mImpl(std::make_unique<Impl>()) {
    mImpl->dir = datasetPath(dir);
    mImpl->name = dir;
    mImpl->options = options;
    try {
        mImpl->start(overwrite);
    } catch (...) {
        mImpl->abandon();
        throw;
    }
}

DatasetWriter::~DatasetWriter() {
    if (!mImpl) return;
    std::error_code ec;
    // After a successful commit tmp no longer exists; anything else is a failed build.
    if (!mImpl->tmp.empty() && fs::exists(mImpl->tmp, ec)) mImpl->abandon();
}

void DatasetWriter::putBrick(const Brick& brick) { mImpl->put(brick); }
void DatasetWriter::putNode(const BrickKey& key, const NodeInfo& node) { mImpl->putNode(key, node); }

void DatasetWriter::commit(DatasetMetadata metadata) {
    try {
        mImpl->commit(std::move(metadata));
    } catch (...) {
        mImpl->abandon();
        throw;
    }
}

std::uint64_t DatasetWriter::bytesWritten() const { return mImpl->bytes; }
std::uint64_t DatasetWriter::bricksWritten() const { return mImpl->bricks; }
double DatasetWriter::storeSeconds() const {
    std::lock_guard<std::mutex> lock(mImpl->mutex);
    return mImpl->storing;
}
const std::string& DatasetWriter::temporaryDir() const { return mImpl->tmpName; }

} // namespace svr
