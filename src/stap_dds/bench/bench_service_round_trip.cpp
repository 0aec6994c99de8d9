// Service round-trip latency through the STAP runtime with the loopback profile: client and server in two
// participants of one process (data through shared memory), the echo server replying with the same payload.
// Reports the median and p99 of the per-call latency as counters. Run by launch_scripts/bench.sh.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "stap_dds/service_client.hpp"
#include "stap_dds/service_server.hpp"
#include "stap_interfaces/msg/DiagnosticsPubSubTypes.h"

namespace {

using Request = stap::msg::EchoRequestPubSubType;
using Reply = stap::msg::EchoReplyPubSubType;

std::shared_ptr<stap::dds::Participant> participant(const char* name) {
  stap::dds::ParticipantOptions options;
  options.name = name;
  options.domain_id = 150;
  return std::make_shared<stap::dds::Participant>(options);
}

void BM_ServiceRoundTrip(benchmark::State& state) {
  const auto payload_bytes = static_cast<std::size_t>(state.range(0));
  auto server_participant = participant("bench_server");
  auto client_participant = participant("bench_client");
  stap::dds::ServiceServer<Request, Reply> server(server_participant, "bench_echo", [](const stap::msg::EchoRequest& r) {
    stap::msg::EchoReply reply;
    reply.text(r.text());
    reply.payload(r.payload());
    return reply;
  });
  stap::dds::ServiceClient<Request, Reply> client(client_participant, "bench_echo");
  if (!client.wait_for_server(std::chrono::seconds(10))) {
    state.SkipWithError("server not discovered");
    return;
  }
  stap::msg::EchoRequest request;
  request.text("bench");
  request.payload(std::vector<uint8_t>(payload_bytes, 0xab));
  const stap::dds::CallOptions options{std::chrono::seconds(30), std::chrono::milliseconds(0)};
  for (int i = 0; i < 3; ++i) client.call(request, options);  // warm-up: allocations, first fragments

  std::vector<double> latencies_us;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const auto reply = client.call(request, options);
    const auto end = std::chrono::steady_clock::now();
    if (reply.status().code() != stap::msg::STATUS_OK || reply.payload().size() != payload_bytes) {
      state.SkipWithError(("call failed: " + reply.status().message()).c_str());
      return;
    }
    latencies_us.push_back(std::chrono::duration<double, std::micro>(end - start).count());
  }
  std::sort(latencies_us.begin(), latencies_us.end());
  auto quantile = [&](double q) { return latencies_us[static_cast<std::size_t>(q * (latencies_us.size() - 1))]; };
  state.counters["median_us"] = quantile(0.5);
  state.counters["p99_us"] = quantile(0.99);
  state.counters["calls"] = static_cast<double>(latencies_us.size());
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * payload_bytes * 2));
}

BENCHMARK(BM_ServiceRoundTrip)->Arg(64)->Iterations(2000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_ServiceRoundTrip)->Arg(1 << 20)->Iterations(200)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_ServiceRoundTrip)->Arg(16 << 20)->Iterations(30)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
