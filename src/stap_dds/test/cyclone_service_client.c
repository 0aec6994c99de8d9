/*
 * A client of STAP services written with Eclipse Cyclone DDS (C API, types from the project's IDL by idlc):
 * the proof that a client of another vendor is served without resends and without related_sample_identity.
 *
 *   cyclone_service_client echo SERVICE [--trials N] [--timeout-ms T] [--verbose]
 *       N times: a new participant, wait until the request writer and the reply reader are matched, send ONE
 *       EchoRequest, wait for its reply; exit 0 when every reply came.
 *   cyclone_service_client solve SERVICE --task TASK [--seed S] [--timeout-ms T]
 *       one SolveRequest, sent once; prints the outcome; exit 0 when the reply's status is OK.
 *
 * Domain from STAP_DOMAIN_ID. It refuses to run unless CYCLONEDDS_URI names a configuration (Cyclone's defaults
 * multicast out of real interfaces) and the network namespace has no interface but lo (exit 3).
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dds/dds.h"
#include "Diagnostics.h"
#include "Planner.h"

/* Every STAP reply starts with the echoed header and the status. */
typedef struct {
  stap_msg_RequestHeader header;
  stap_msg_ReplyStatus status;
} reply_head;

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

/* /proc/net/dev lists the interfaces of this process's network namespace (/sys/class/net may show the host's). */
static int loopback_only_namespace(void) {
  FILE* dev = fopen("/proc/net/dev", "r");
  if (!dev) return 0;
  char line[512];
  int ok = 1, interfaces = 0;
  while (fgets(line, sizeof line, dev)) {
    char* colon = strchr(line, ':');
    if (!colon) continue; /* the two header lines */
    *colon = '\0';
    char* name = line;
    while (*name == ' ') ++name;
    ++interfaces;
    if (strcmp(name, "lo") != 0) ok = 0;
  }
  fclose(dev);
  return ok && interfaces > 0;
}

typedef void (*reply_callback)(const void* reply, void* arg);

typedef struct {
  const dds_topic_descriptor_t* request_type;
  const dds_topic_descriptor_t* reply_type;
  void* request; /* its header is filled in per call */
  const char* service;
  int domain;
  double timeout_ms;
  reply_callback on_reply;
  void* on_reply_arg;
} call_spec;

typedef struct {
  int replied;
  double discovery_ms; /* participant creation to both endpoints matched */
  double reply_ms;     /* the one write to the reply */
  stap_msg_StatusCode code;
  char message[512];
} call_result;


static dds_qos_t* service_qos(void) {
  /* The STAP services preset: reliable, volatile, keep-last 16. */
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 16);
  return qos;
}

/* One call from a fresh participant: the request is written exactly once, right after discovery. */
static int single_shot(const call_spec* spec, const char* client_id, call_result* result) {
  memset(result, 0, sizeof(*result));
  const double start = now_ms();
  const dds_entity_t participant = dds_create_participant((dds_domainid_t)spec->domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone_service_client: dds_create_participant: %s\n", dds_strretcode(participant));
    return -1;
  }
  char request_topic[256], reply_topic[256];
  snprintf(request_topic, sizeof request_topic, "rq/stap/%sRequest", spec->service);
  snprintf(reply_topic, sizeof reply_topic, "rr/stap/%sReply", spec->service);
  dds_qos_t* qos = service_qos();
  const dds_entity_t rq = dds_create_topic(participant, spec->request_type, request_topic, NULL, NULL);
  const dds_entity_t rr = dds_create_topic(participant, spec->reply_type, reply_topic, NULL, NULL);
  const dds_entity_t writer = dds_create_writer(participant, rq, qos, NULL);
  const dds_entity_t reader = dds_create_reader(participant, rr, qos, NULL);
  dds_delete_qos(qos);
  if (rq < 0 || rr < 0 || writer < 0 || reader < 0) {
    fprintf(stderr, "cyclone_service_client: could not create the endpoints of '%s'\n", spec->service);
    dds_delete(participant);
    return -1;
  }
  const double deadline = start + spec->timeout_ms;
  for (;;) {
    dds_publication_matched_status_t pub;
    dds_subscription_matched_status_t sub;
    dds_get_publication_matched_status(writer, &pub);
    dds_get_subscription_matched_status(reader, &sub);
    if (pub.current_count > 0 && sub.current_count > 0) break;
    if (now_ms() > deadline) {
      snprintf(result->message, sizeof result->message, "no server of '%s' matched within %.0f ms", spec->service,
               spec->timeout_ms);
      dds_delete(participant);
      return 0;
    }
    dds_sleepfor(DDS_MSECS(1));
  }
  result->discovery_ms = now_ms() - start;
  stap_msg_RequestHeader* header = (stap_msg_RequestHeader*)spec->request;
  header->client_id = (char*)client_id;
  header->sequence_number = 1;
  const double sent = now_ms();
  const dds_return_t written = dds_write(writer, spec->request);
  header->client_id = NULL;
  if (written != DDS_RETCODE_OK) {
    snprintf(result->message, sizeof result->message, "dds_write: %s", dds_strretcode(written));
    dds_delete(participant);
    return 0;
  }
  while (!result->replied && now_ms() < sent + spec->timeout_ms) {
    void* samples[8] = {NULL};
    dds_sample_info_t infos[8];
    const int n = dds_take(reader, samples, infos, 8, 8);
    for (int i = 0; i < n; ++i) {
      const reply_head* head = (const reply_head*)samples[i];
      /* Replies to other clients of the service are not ours: correlation is the payload's header. */
      if (!infos[i].valid_data || strcmp(head->header.client_id, client_id) != 0 ||
          head->header.sequence_number != 1 || result->replied)
        continue;
      result->replied = 1;
      result->reply_ms = now_ms() - sent;
      result->code = head->status.code;
      snprintf(result->message, sizeof result->message, "%s", head->status.message ? head->status.message : "");
      if (spec->on_reply) spec->on_reply(samples[i], spec->on_reply_arg);
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    if (!result->replied) dds_sleepfor(DDS_MSECS(1));
  }
  if (!result->replied)
    snprintf(result->message, sizeof result->message, "no reply within %.0f ms of the one request", spec->timeout_ms);
  dds_delete(participant);
  return 0;
}

static int run_echo(call_spec* spec, int trials, int verbose) {
  stap_msg_EchoRequest request;
  memset(&request, 0, sizeof request);
  request.text = "single shot from Cyclone DDS";
  spec->request = &request;
  spec->request_type = &stap_msg_EchoRequest_desc;
  spec->reply_type = &stap_msg_EchoReply_desc;
  int received = 0;
  double discovery_total = 0, reply_max = 0;
  for (int trial = 0; trial < trials; ++trial) {
    char client_id[64];
    snprintf(client_id, sizeof client_id, "cyclone.%d.%d", (int)getpid(), trial);
    call_result result;
    if (single_shot(spec, client_id, &result) < 0) return 1;
    if (verbose)
      printf("trial %d: %s, discovery %.1f ms, reply %.1f ms\n", trial, result.replied ? "replied" : "lost",
             result.discovery_ms, result.reply_ms);
    if (result.replied && result.code == stap_msg_STATUS_OK) {
      ++received;
      discovery_total += result.discovery_ms;
      if (result.reply_ms > reply_max) reply_max = result.reply_ms;
    } else {
      printf("trial %d: %s%s\n", trial, result.replied ? "error reply: " : "LOST: ", result.message);
    }
  }
  printf("received %d of %d replies (one request each, sent once right after discovery); "
         "mean discovery %.1f ms, slowest reply %.1f ms\n",
         received, trials, received ? discovery_total / received : 0.0, reply_max);
  return received == trials ? 0 : 1;
}

static void print_solve(const void* sample, void* arg) {
  (void)arg;
  const stap_msg_SolveReply* reply = (const stap_msg_SolveReply*)sample;
  printf("solve %s seed %" PRIu64 ": status %d%s%s\n", reply->task, reply->seed, (int)reply->status.code,
         reply->status.message && reply->status.message[0] ? ", " : "", reply->status.message);
  printf("first plan: predicted success %.3f, %u steps; executed %u steps; task success: %s (sub-goals %.2f)\n",
         reply->first_plan.predicted_success, (unsigned)reply->first_plan.plan._length,
         (unsigned)reply->steps._length, reply->success ? "yes" : "no", reply->subgoal_completion);
}

static int run_solve(call_spec* spec, const char* task, unsigned long long seed) {
  stap_msg_SolveRequest request;
  memset(&request, 0, sizeof request);
  request.task = (char*)task;
  request.method = "";
  request.preset = "";
  request.render_directory = "";
  request.seed = seed;
  spec->request = &request;
  spec->request_type = &stap_msg_SolveRequest_desc;
  spec->reply_type = &stap_msg_SolveReply_desc;
  spec->on_reply = print_solve;
  char client_id[64];
  snprintf(client_id, sizeof client_id, "cyclone.%d", (int)getpid());
  call_result result;
  if (single_shot(spec, client_id, &result) < 0) return 1;
  if (!result.replied) {
    printf("LOST: %s\n", result.message);
    return 1;
  }
  printf("one request, sent once after %.0f ms of discovery; reply after %.0f ms\n", result.discovery_ms,
         result.reply_ms);
  return result.code == stap_msg_STATUS_OK ? 0 : 1;
}

static int usage(void) {
  fprintf(stderr,
          "usage: cyclone_service_client echo SERVICE [--trials N] [--timeout-ms T] [--verbose]\n"
          "       cyclone_service_client solve SERVICE --task TASK [--seed S] [--timeout-ms T]\n");
  return 2;
}

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  const char* uri = getenv("CYCLONEDDS_URI");
  if (!uri || !uri[0]) {
    fprintf(stderr, "cyclone_service_client: CYCLONEDDS_URI is not set; refusing Cyclone's default transports\n");
    return 3;
  }
  if (!loopback_only_namespace()) {
    fprintf(stderr, "cyclone_service_client: a network interface other than lo exists; run inside "
                    "'unshare -n' (Cyclone must never reach a real network)\n");
    return 3;
  }
  call_spec spec;
  memset(&spec, 0, sizeof spec);
  spec.service = argv[2];
  spec.timeout_ms = 5000;
  const char* domain = getenv("STAP_DOMAIN_ID");
  spec.domain = domain && domain[0] ? atoi(domain) : 0;
  int trials = 1, verbose = 0;
  const char* task = NULL;
  unsigned long long seed = 0;
  for (int i = 3; i < argc; ++i) {
    if (strcmp(argv[i], "--verbose") == 0) {
      verbose = 1;
      continue;
    }
    if (i + 1 >= argc) return usage();
    if (strcmp(argv[i], "--trials") == 0) trials = atoi(argv[++i]);
    else if (strcmp(argv[i], "--timeout-ms") == 0) spec.timeout_ms = atof(argv[++i]);
    else if (strcmp(argv[i], "--task") == 0) task = argv[++i];
    else if (strcmp(argv[i], "--seed") == 0) seed = strtoull(argv[++i], NULL, 10);
    else return usage();
  }
  if (strcmp(argv[1], "echo") == 0 && trials > 0) return run_echo(&spec, trials, verbose);
  if (strcmp(argv[1], "solve") == 0 && task) return run_solve(&spec, task, seed);
  return usage();
}
