// The server's HTTP API (docs/PROTOCOL.md): the dataset list and descriptions, the lossless
// render for screenshots, the health check. The token, when the server wants one, travels in the
// Authorization header and is kept in sessionStorage (this tab only), never in a URL.

const TOKEN_KEY = "svr.token";

// An answer that was not 200: `status` is the HTTP status (0 when the server did not answer)
// and the message is the server's one-line error.
export class ApiError extends Error {
  constructor(status, message) {
    super(message);
    this.status = status;
  }
}

export class Api {
  constructor(base = "") {
    this.base = base;
    this.token = sessionStorage.getItem(TOKEN_KEY) || "";
  }

  setToken(token) {
    this.token = token;
    if (token) sessionStorage.setItem(TOKEN_KEY, token);
    else sessionStorage.removeItem(TOKEN_KEY);
  }

  async datasets() {
    return (await this.json("GET", "/api/v1/datasets")).datasets;
  }

  async describe(name) {
    return this.json("GET", `/api/v1/datasets/${encodeURIComponent(name)}`);
  }

  // The final frame of `view` (a view JSON with `dataset`) as a PNG Blob.
  async renderPng(view) {
    const response = await this.request("POST", "/api/v1/render", { ...view, format: "png" });
    return response.blob();
  }

  // True when the server answers its health check: tells "unreachable" from "refusing".
  async healthy() {
    try {
      const response = await fetch(this.base + "/healthz", { cache: "no-store" });
      return response.ok;
    } catch {
      return false;
    }
  }

  async json(method, path, body) {
    return (await this.request(method, path, body)).json();
  }

  async request(method, path, body) {
    const headers = {};
    if (this.token) headers.Authorization = `Bearer ${this.token}`;
    if (body !== undefined) headers["Content-Type"] = "application/json";
    let response;
    try {
      response = await fetch(this.base + path, {
        method,
        headers,
        body: body === undefined ? undefined : JSON.stringify(body),
        cache: "no-store",
      });
    } catch {
      throw new ApiError(0, "the server does not answer (is svr-server running?)");
    }
    if (response.ok) return response;
    let message = `${method} ${path}: HTTP ${response.status}`;
    try {
      const error = await response.json();
      if (typeof error.error === "string") message = error.error;
    } catch {
      // not JSON (a proxy's page): keep the status line
    }
    throw new ApiError(response.status, message);
  }
}
