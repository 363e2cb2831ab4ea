// Fixtures of the server tests: small phantom datasets built by the real builder under one data
// folder, the real svr-server started on 127.0.0.1:0 (its port read from its first line, the
// process killed and reaped by the destructor), and a small Beast HTTP client whose every
// exchange is bounded in time.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http.hpp>

#include "builder/octree_builder.h"
#include "phantoms/phantom.h"

extern char** environ;

namespace svr::test {

namespace http = boost::beast::http;
using HttpRequest = http::request<http::string_body>;
using HttpResponse = http::response<http::string_body>;
using namespace std::chrono_literals;

inline const std::string kServerBinary = SVR_BINARY_DIR "/bin/svr-server";
inline const std::string kRenderBinary = SVR_BINARY_DIR "/bin/svr-render";

// A fresh temporary folder, removed with everything in it at the end.
class TempDir {
public:
    explicit TempDir(const std::string& tag) {
        static int counter = 0;
        mPath =
            (std::filesystem::temp_directory_path() /
             ("svr-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++)))
                .string();
        std::filesystem::remove_all(mPath);
        std::filesystem::create_directories(mPath);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(mPath, ec);
    }
    const std::string& path() const { return mPath; }
    std::string file(const std::string& name) const { return mPath + "/" + name; }

private:
    std::string mPath;
};

// The data folder every server of this test process serves: "ct" (Hounsfield, 48x40x32) and
// "labels" (the statues, 32x32x32), built once.
inline const std::string& testDataDir() {
    static TempDir dir("server-data");
    static bool built = [] {
        for (auto [name, spec] : {std::pair<const char*, const char*>{"ct", "phantom:ct:48x40x32"},
                                  {"labels", "phantom:labels:32x32x32"}}) {
            PhantomPtr phantom = createPhantomFromSpec(spec);
            BuildOptions options;
            options.brickEdge = 16;
            options.showProgress = false;
            options.threads = 2;
            buildDataset(*phantom, dir.file(name), options);
        }
        return true;
    }();
    (void)built;
    return dir.path();
}

inline void writeText(const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary);
    f << text;
}

inline std::string readText(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

// A child process with its stdout on a pipe and its stderr in a file; killed and reaped at
// the end whatever happened.
class Process {
public:
    Process(const std::vector<std::string>& args, const std::vector<std::string>& extraEnv,
            const std::string& stderrPath)
        : mStderrPath(stderrPath) {
        std::vector<std::string> env;
        for (char** e = environ; *e; ++e)
            env.emplace_back(*e);
        for (const auto& e : extraEnv)
            env.push_back(e);
        std::vector<char*> argv, envp;
        for (const auto& a : args)
            argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        for (const auto& e : env)
            envp.push_back(const_cast<char*>(e.c_str()));
        envp.push_back(nullptr);
        int fds[2];
        if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
        mPid = ::fork();
        if (mPid < 0) throw std::runtime_error("fork failed");
        if (mPid == 0) { // only async-signal-safe calls until exec
            ::dup2(fds[1], 1);
            int err = ::open(stderrPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
            if (err >= 0) ::dup2(err, 2);
            ::close(fds[0]);
            ::execve(argv[0], argv.data(), envp.data());
            ::_exit(127);
        }
        ::close(fds[1]);
        mOut = fds[0];
    }
    ~Process() {
        if (mPid > 0 && !mReaped) {
            ::kill(mPid, SIGKILL);
            int status = 0;
            ::waitpid(mPid, &status, 0);
        }
        if (mOut >= 0) ::close(mOut);
    }
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;

    pid_t pid() const { return mPid; }

    // The next line of stdout, or "" at EOF or after `timeout`.
    std::string readLine(std::chrono::milliseconds timeout) {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        for (;;) {
            auto nl = mPending.find('\n');
            if (nl != std::string::npos) {
                std::string line = mPending.substr(0, nl);
                mPending.erase(0, nl + 1);
                return line;
            }
            auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                deadline - std::chrono::steady_clock::now());
            if (left.count() <= 0) return "";
            pollfd p{mOut, POLLIN, 0};
            if (::poll(&p, 1, int(left.count())) <= 0) continue;
            char buffer[4096];
            ssize_t n = ::read(mOut, buffer, sizeof buffer);
            if (n <= 0) return "";
            mPending.append(buffer, std::size_t(n));
        }
    }

    // Waits up to `limit` for the exit; its code, or -1 (still running, or killed by a signal).
    int waitExit(std::chrono::milliseconds limit) {
        const auto deadline = std::chrono::steady_clock::now() + limit;
        for (;;) {
            int status = 0;
            pid_t r = ::waitpid(mPid, &status, WNOHANG);
            if (r == mPid) {
                mReaped = true;
                return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
            }
            if (std::chrono::steady_clock::now() >= deadline) return -1;
            std::this_thread::sleep_for(5ms);
        }
    }

    std::string stderrText() const { return readText(mStderrPath); }

private:
    pid_t mPid = -1;
    int mOut = -1;
    bool mReaped = false;
    std::string mPending;
    std::string mStderrPath;
};

// svr-server on 127.0.0.1:0 over the test data (unless --data is among `args`).
class ServerProcess {
public:
    explicit ServerProcess(std::vector<std::string> args = {},
                           std::vector<std::string> extraEnv = {})
        : mLogDir("server-log") {
        std::vector<std::string> all{kServerBinary, "--listen", "127.0.0.1:0", "--backend", "cpu"};
        bool hasData = false;
        for (const auto& a : args)
            hasData |= a == "--data";
        if (!hasData) all.insert(all.end(), {"--data", testDataDir()});
        all.insert(all.end(), args.begin(), args.end());
        mProcess = std::make_unique<Process>(all, extraEnv, mLogDir.file("stderr.txt"));
        const std::string prefix = "svr-server listening on http://127.0.0.1:";
        for (;;) {
            std::string line = mProcess->readLine(30s);
            if (line.empty())
                throw std::runtime_error("svr-server did not start: " + mProcess->stderrText());
            if (line.rfind(prefix, 0) == 0) {
                mPort = (unsigned short)std::stoi(line.substr(prefix.size()));
                break;
            }
        }
    }
    unsigned short port() const { return mPort; }
    Process& process() { return *mProcess; }
    std::string log() const { return mProcess->stderrText(); }
    // Sends `signal`; the exit code within `limit`, or -1.
    int stop(int signal, std::chrono::milliseconds limit) {
        ::kill(mProcess->pid(), signal);
        return mProcess->waitExit(limit);
    }

private:
    TempDir mLogDir;
    std::unique_ptr<Process> mProcess;
    unsigned short mPort = 0;
};

// One connection to the server; every exchange must finish within `timeout`.
class HttpConnection {
public:
    explicit HttpConnection(unsigned short port, std::chrono::seconds timeout = 30s)
        : mStream(mIoc), mTimeout(timeout) {
        boost::beast::error_code result = boost::asio::error::timed_out;
        mStream.expires_after(mTimeout);
        mStream.async_connect({boost::asio::ip::make_address("127.0.0.1"), port},
                              [&](boost::beast::error_code ec) { result = ec; });
        run();
        if (result) throw std::runtime_error("connect: " + result.message());
    }

    HttpResponse exchange(HttpRequest request) {
        request.prepare_payload();
        auto serializer = std::make_shared<HttpRequest>(std::move(request));
        boost::beast::error_code result = boost::asio::error::timed_out;
        mStream.expires_after(mTimeout);
        http::async_write(mStream, *serializer, [&](boost::beast::error_code ec, std::size_t) {
            if (ec) {
                result = ec;
                return;
            }
            readResponse(result);
        });
        run();
        if (result) throw std::runtime_error("exchange: " + result.message());
        return mParser->release();
    }

    // Writes `bytes` as they are, then reads one response.
    HttpResponse raw(const std::string& bytes) {
        boost::beast::error_code result = boost::asio::error::timed_out;
        mStream.expires_after(mTimeout);
        boost::asio::async_write(mStream, boost::asio::buffer(bytes),
                                 [&](boost::beast::error_code ec, std::size_t) {
                                     if (ec) {
                                         result = ec;
                                         return;
                                     }
                                     readResponse(result);
                                 });
        run();
        if (result) throw std::runtime_error("raw exchange: " + result.message());
        return mParser->release();
    }

    // True when the server has closed the connection (reads EOF within the timeout).
    bool closedByServer() {
        boost::beast::error_code result = boost::asio::error::timed_out;
        char byte;
        mStream.expires_after(mTimeout);
        mStream.async_read_some(boost::asio::buffer(&byte, 1),
                                [&](boost::beast::error_code ec, std::size_t) { result = ec; });
        run();
        return result == boost::asio::error::eof || result == boost::asio::error::connection_reset;
    }

private:
    void readResponse(boost::beast::error_code& result) {
        mParser.emplace();
        mParser->body_limit(256u << 20);
        mParser->skip(false);
        http::async_read(mStream, mBuffer, *mParser,
                         [&result](boost::beast::error_code ec, std::size_t) { result = ec; });
    }
    void run() {
        mIoc.restart();
        mIoc.run();
    }

    boost::asio::io_context mIoc;
    boost::beast::tcp_stream mStream;
    boost::beast::flat_buffer mBuffer;
    std::optional<http::response_parser<http::string_body>> mParser;
    std::chrono::seconds mTimeout;
};

inline HttpRequest makeRequest(http::verb verb, const std::string& target,
                               const std::string& body = "", const std::string& token = "") {
    HttpRequest r{verb, target, 11};
    r.set(http::field::host, "127.0.0.1");
    if (!body.empty()) {
        r.set(http::field::content_type, "application/json");
        r.body() = body;
    }
    if (!token.empty()) r.set(http::field::authorization, "Bearer " + token);
    r.keep_alive(true);
    return r;
}

inline HttpResponse httpGet(unsigned short port, const std::string& target,
                            const std::string& token = "") {
    return HttpConnection(port).exchange(makeRequest(http::verb::get, target, "", token));
}

inline HttpResponse httpPost(unsigned short port, const std::string& target,
                             const std::string& body, const std::string& token = "") {
    return HttpConnection(port).exchange(makeRequest(http::verb::post, target, body, token));
}

// A WebSocket upgrade request of /api/v1/stream as a browser on `origin` would send it.
inline std::string upgradeRequest(unsigned short port, const std::string& origin) {
    std::string r = "GET /api/v1/stream HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                    "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n";
    if (!origin.empty()) r += "Origin: " + origin + "\r\n";
    return r + "\r\n";
}

} // namespace svr::test
