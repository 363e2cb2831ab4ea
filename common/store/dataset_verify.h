// The check of a copied dataset (svr-preprocess verify): Berkeley DB's own verify of bricks.db
// (structure, every page's checksum, key order), the metadata (format version and checksum),
// then every brick of every method and level the node index names, read and decoded through
// its record checksums. Datasets are read-only folders that nodes share or copy; this says
// whether a copy is whole before a server serves it.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace svr {

struct VerifyReport {
    std::string databaseProblem;   // Db::verify's complaint, or ""
    std::string metadataProblem;   // opening the dataset failed: why, or ""
    std::int64_t bricks = 0;       // bricks the node index names (all methods and levels)
    std::int64_t uniformBricks = 0; // of them, stored as one value
    std::int64_t checked = 0;      // read and decoded without a fault
    std::uint64_t payloadBytes = 0; // decoded bytes of the bricks checked
    struct Broken {
        std::string brick;   // "split L2 (3,0,1)"
        std::string problem; // the store's error
    };
    std::vector<Broken> broken; // the first kMaxListed faults
    std::int64_t brokenCount = 0;
    bool ok() const {
        return databaseProblem.empty() && metadataProblem.empty() && brokenCount == 0;
    }
    static constexpr std::size_t kMaxListed = 20;
};

// `threads`: reader threads (0: the hardware's); `progress(done, total)` after each brick.
VerifyReport verifyDataset(const std::string& dir, unsigned threads = 0,
                           const std::function<void(std::int64_t, std::int64_t)>& progress = {});

} // namespace svr
