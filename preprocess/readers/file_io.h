// Small file helpers the readers share: sizes, prefixes (plain or through gzip), gzip magic, and
// the confinement of a detached NRRD data file to its header's folder. All errors name the file.
#pragma once

#include <cstdint>
#include <string>

namespace svr {

// Size in bytes of a regular file; svr::Error if missing, unreadable or not a regular file.
std::uint64_t regularFileSize(const std::string& path);

bool fileExists(const std::string& path);

// Up to `maxBytes` bytes starting at `offset` (fewer at the end of the file).
std::string readFileBytes(const std::string& path, std::uint64_t offset, std::size_t maxBytes);

// True when the file has the gzip magic (1f 8b) at `offset`.
bool hasGzipMagic(const std::string& path, std::uint64_t offset = 0);

// Up to `maxBytes` decompressed bytes from the start of the gzip stream at `offset`; svr::Error
// naming the file when the stream is corrupt (a short stream just gives fewer bytes).
std::string readGzipPrefix(const std::string& path, std::uint64_t offset, std::size_t maxBytes);

// The folder holding `path` ("." for a bare name).
std::string parentFolder(const std::string& path);

// `name` (as written in the header at `headerPath`) resolved against the header's folder. Refused
// (svr::Error naming the header) when it is absolute and outside that folder, escapes it with
// "..", or reaches outside it through a symbolic link; also when it does not exist.
std::string confinedDataPath(const std::string& headerPath, const std::string& name);

bool endsWith(const std::string& text, const std::string& suffix);
std::string lowerCase(std::string text);

} // namespace svr
