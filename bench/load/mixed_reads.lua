-- wrk script: GET requests spread over the paths given after `--`.
local paths = {}
local counter = 0

init = function(args)
    for i, path in ipairs(args) do paths[i] = path end
end

request = function()
    counter = counter + 1
    return wrk.format("GET", paths[(counter % #paths) + 1])
end

done = function(summary, latency, requests)
    io.write(string.format("requests %d\n", summary.requests))
    io.write(string.format("errors connect %d read %d write %d status %d timeout %d\n",
        summary.errors.connect, summary.errors.read, summary.errors.write,
        summary.errors.status, summary.errors.timeout))
    io.write(string.format("p50_ms %.3f\np99_ms %.3f\n",
        latency:percentile(50) / 1000.0, latency:percentile(99) / 1000.0))
end
