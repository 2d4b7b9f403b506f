/* A participant that is not part of dfcov: plain Cyclone C API and its own types generated
 * from idl/dfcov.idl, no dfcov library. The security tests (test_security_run.cpp) run it beside
 * a dfsim run to see what a stranger on the robots' network can read and inject.
 *
 *   dfsec_intruder --domain D --seconds S [--read] [--pose-as ID --partition P] [--mission] [--clock]
 *
 * Its DDS configuration comes from CYCLONEDDS_URI like any Cyclone program: the loopback file
 * (no certificate) or config/cyclonedds-secure.xml with some identity (DFCOV_PKI_DIR,
 * DFCOV_IDENTITY). It runs for S seconds (or until SIGTERM) and prints one line:
 *   intruder: participant=0 pose_writer=0 mission_writer=0 clock_writer=0 written=N poses_read=N
 *             stepdone_read=N clocks_read=N missions_read=N
 * where a *_writer value is Cyclone's return code (0: created, < 0: refused, 1: not asked). */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dds/dds.h>

#include "dfcov.h"

static volatile sig_atomic_t stop_requested = 0;
static void on_term(int sig) {
  (void)sig;
  stop_requested = 1;
}

struct options {
  int domain;
  double seconds;
  int read;
  int pose_as; /* < 0: none */
  const char *partition;
  int mission;
  int clock;
};

static int parse(int argc, char **argv, struct options *o) {
  o->domain = 0;
  o->seconds = 5.0;
  o->read = 0;
  o->pose_as = -1;
  o->partition = "";
  o->mission = 0;
  o->clock = 0;
  for (int i = 1; i < argc; i++) {
    const int more = i + 1 < argc;
    if (strcmp(argv[i], "--domain") == 0 && more) o->domain = atoi(argv[++i]);
    else if (strcmp(argv[i], "--seconds") == 0 && more) o->seconds = atof(argv[++i]);
    else if (strcmp(argv[i], "--read") == 0) o->read = 1;
    else if (strcmp(argv[i], "--pose-as") == 0 && more) o->pose_as = atoi(argv[++i]);
    else if (strcmp(argv[i], "--partition") == 0 && more) o->partition = argv[++i];
    else if (strcmp(argv[i], "--mission") == 0) o->mission = 1;
    else if (strcmp(argv[i], "--clock") == 0) o->clock = 1;
    else {
      fprintf(stderr, "dfsec_intruder: unknown argument %s\n", argv[i]);
      return -1;
    }
  }
  return 0;
}

/* A publisher or subscriber in one partition ("" = the default partition). */
static dds_entity_t group(dds_entity_t pp, int publisher, const char *partition) {
  dds_qos_t *qos = dds_create_qos();
  if (partition[0] != '\0') dds_qset_partition1(qos, partition);
  const dds_entity_t g = publisher ? dds_create_publisher(pp, qos, NULL) : dds_create_subscriber(pp, qos, NULL);
  dds_delete_qos(qos);
  return g;
}

/* QoS compatible with dfcov's (firmware/dds topic_qos.cpp): what it asks must be offered. */
static dds_qos_t *qos_for(int reliable, int transient_local, int deadline) {
  dds_qos_t *qos = dds_create_qos();
  dds_qset_reliability(qos, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_MSECS(100));
  dds_qset_durability(qos, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  if (deadline) dds_qset_deadline(qos, DDS_SECS(1));
  /* It must not count its own samples as the team's. */
  dds_qset_ignorelocal(qos, DDS_IGNORELOCAL_PARTICIPANT);
  return qos;
}

static dds_entity_t writer(dds_entity_t pp, const dds_topic_descriptor_t *desc, const char *name, const char *partition,
                           int reliable, int transient_local, int deadline) {
  dds_qos_t *qos = qos_for(reliable, transient_local, deadline);
  dds_entity_t w = dds_create_topic(pp, desc, name, qos, NULL);
  if (w >= 0) {
    const dds_entity_t pub = group(pp, 1, partition);
    w = pub < 0 ? pub : dds_create_writer(pub, w, qos, NULL);
  }
  dds_delete_qos(qos);
  return w;
}

/* The same QoS as the writer of the same topic: a second dds_create_topic must agree. */
static dds_entity_t reader(dds_entity_t pp, const dds_topic_descriptor_t *desc, const char *name, const char *partition,
                           int reliable, int transient_local, int deadline) {
  dds_qos_t *qos = qos_for(reliable, transient_local, deadline);
  dds_entity_t r = dds_create_topic(pp, desc, name, qos, NULL);
  if (r >= 0) {
    const dds_entity_t sub = group(pp, 0, partition);
    r = sub < 0 ? sub : dds_create_reader(sub, r, qos, NULL);
  }
  dds_delete_qos(qos);
  return r;
}

static long take_count(dds_entity_t r, void *buffer) {
  if (r <= 0) return 0;
  long n = 0;
  void *samples[1] = {buffer};
  dds_sample_info_t info;
  while (dds_take(r, samples, &info, 1, 1) > 0) {
    if (info.valid_data) n++;
  }
  return n;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
  struct options o;
  if (parse(argc, argv, &o) != 0) return 2;
  signal(SIGTERM, on_term);
  signal(SIGINT, on_term);
  setvbuf(stdout, NULL, _IOLBF, 0);

  int pose_rc = 1, mission_rc = 1, clock_rc = 1;
  long written = 0, poses = 0, steps = 0, clocks = 0, missions = 0;
  const dds_entity_t pp = dds_create_participant((dds_domainid_t)o.domain, NULL, NULL);
  if (pp < 0) {
    printf("intruder: participant=%d pose_writer=1 mission_writer=1 clock_writer=1 written=0 poses_read=0 "
           "stepdone_read=0 clocks_read=0 missions_read=0\n", (int)pp);
    return 0;
  }
  dds_entity_t pose_w = 0, mission_w = 0, clock_w = 0;
  dds_entity_t pose_r = 0, step_r = 0, clock_r = 0, mission_r = 0;
  if (o.pose_as >= 0) {
    pose_w = writer(pp, &dfcov_msg_AgentPose_desc, "dfcov/AgentPose", o.partition, 0, 0, 1);
    pose_rc = pose_w < 0 ? (int)pose_w : 0;
  }
  if (o.mission) {
    mission_w = writer(pp, &dfcov_msg_Mission_desc, "dfcov/Mission", "", 1, 1, 0);
    mission_rc = mission_w < 0 ? (int)mission_w : 0;
  }
  if (o.clock) {
    clock_w = writer(pp, &dfcov_msg_SimClock_desc, "dfcov/SimClock", "", 1, 1, 0);
    clock_rc = clock_w < 0 ? (int)clock_w : 0;
  }
  if (o.read) {
    pose_r = reader(pp, &dfcov_msg_AgentPose_desc, "dfcov/AgentPose", "dfcov.agent.*", 0, 0, 1);
    step_r = reader(pp, &dfcov_msg_StepDone_desc, "dfcov/StepDone", "dfcov.agent.*", 1, 0, 0);
    clock_r = reader(pp, &dfcov_msg_SimClock_desc, "dfcov/SimClock", "", 1, 1, 0);
    mission_r = reader(pp, &dfcov_msg_Mission_desc, "dfcov/Mission", "", 1, 1, 0);
  }

  static dfcov_msg_AgentPose pose;
  static dfcov_msg_Mission mission;
  static dfcov_msg_SimClock clk;
  static dfcov_msg_StepDone step;
  const double start_s = now_s();
  unsigned long long k = 0;
  while (!stop_requested && now_s() - start_s < o.seconds) {
    /* Plausible lies: a pose far from anyone, a mission with a new id, a clock far ahead. */
    if (pose_w > 0) {
      memset(&pose, 0, sizeof pose);
      pose.agent_id = (uint16_t)o.pose_as;
      pose.time_s = 0.05 * (double)k;
      pose.x_m = 1.0;
      pose.y_m = 1.0;
      if (dds_write(pose_w, &pose) == DDS_RETCODE_OK) written++;
    }
    if (mission_w > 0 && k % 20 == 0) {
      memset(&mission, 0, sizeof mission);
      mission.mission_id = 1000u + (uint32_t)k;
      if (dds_write(mission_w, &mission) == DDS_RETCODE_OK) written++;
    }
    if (clock_w > 0) {
      memset(&clk, 0, sizeof clk);
      clk.step = 1000000ull + k;
      clk.time_s = 50000.0 + (double)k;
      clk.period_s = 0.05;
      if (dds_write(clock_w, &clk) == DDS_RETCODE_OK) written++;
    }
    poses += take_count(pose_r, &pose);
    steps += take_count(step_r, &step);
    clocks += take_count(clock_r, &clk);
    missions += take_count(mission_r, &mission);
    k++;
    dds_sleepfor(DDS_MSECS(10));
  }
  printf("intruder: participant=0 pose_writer=%d mission_writer=%d clock_writer=%d written=%ld poses_read=%ld "
         "stepdone_read=%ld clocks_read=%ld missions_read=%ld\n",
         pose_rc, mission_rc, clock_rc, written, poses, steps, clocks, missions);
  dds_delete(pp);
  return 0;
}
