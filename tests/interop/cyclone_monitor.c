/* cyclone_monitor: a second vendor's reader of the alignment states, for the lab's monitor host.
 * Reads tadds::AlignmentState with Cyclone DDS (types from idlc on idl/AlignmentState.idl) and checks
 * every sample it reads: a finite attitude with unit quaternions, positive finite 1-sigmas, and
 * per sensor a seq and a stamp that never go back. Prints one line per sensor at the end.
 *
 *   cyclone_monitor TOPIC DOMAIN TIMEOUT_S
 *
 * Ends 5 s after the last state (once one came) or at TIMEOUT_S. Exit 0: states read and all good;
 * 1: error; 2: no state read; 3: a state failed a check (each failure is printed). The network is
 * chosen by CYCLONEDDS_URI. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "AlignmentState.h"
#include "dds/dds.h"

#define MAX_SENSORS 256

typedef struct {
  uint32_t id;
  unsigned long long count, last_seq;
  long long last_stamp;
} Seen;

static int finite_n(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!isfinite(v[i])) return 0;
  return 1;
}

static int positive_n(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!(v[i] > 0.0) || !isfinite(v[i])) return 0;
  return 1;
}

static int unit_q(const double* q) {
  const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return fabs(n - 1.0) < 1e-6;
}

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: cyclone_monitor TOPIC DOMAIN TIMEOUT_S\n");
    return 1;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[2]);
  const double timeout_s = atof(argv[3]);
  dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "cyclone_monitor: create participant: %s\n", dds_strretcode(pp));
    return 1;
  }
  dds_entity_t tp = dds_create_topic(pp, &tadds_AlignmentState_desc, argv[1], NULL, NULL);
  if (tp < 0) {
    fprintf(stderr, "cyclone_monitor: create topic: %s\n", dds_strretcode(tp));
    return 1;
  }
  /* Reliable, volatile, keep all: matches the tadds alignment writer (reliable, transient local). */
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_entity_t rd = dds_create_reader(pp, tp, q, NULL);
  dds_delete_qos(q);
  if (rd < 0) {
    fprintf(stderr, "cyclone_monitor: create reader: %s\n", dds_strretcode(rd));
    return 1;
  }
  Seen seen[MAX_SENSORS];
  int n_seen = 0, bad = 0;
  tadds_AlignmentState s;
  void* samples[1] = {&s};
  dds_sample_info_t info;
  const dds_time_t end = dds_time() + (dds_time_t)(timeout_s * 1e9);
  dds_time_t last = 0;
  while (dds_time() < end && !(last != 0 && dds_time() - last > DDS_SECS(5))) {
    memset(&s, 0, sizeof s);
    const dds_return_t n = dds_take(rd, samples, &info, 1, 1);
    if (n < 0) {
      fprintf(stderr, "cyclone_monitor: take: %s\n", dds_strretcode(n));
      return 1;
    }
    if (n == 0 || !info.valid_data) {
      dds_sleepfor(DDS_MSECS(10));
      continue;
    }
    last = dds_time();
    int k = 0;
    while (k < n_seen && seen[k].id != s.sensor_id) ++k;
    if (k == n_seen) {
      if (n_seen == MAX_SENSORS) continue;
      seen[n_seen].id = s.sensor_id;
      seen[n_seen].count = 0;
      ++n_seen;
    }
    Seen* e = &seen[k];
    const char* why = NULL;
    if (!finite_n(s.q_bn, 4) || !unit_q(s.q_bn) || !finite_n(s.q_ab, 4) || !unit_q(s.q_ab))
      why = "attitude or mounting quaternion not finite or not unit";
    else if (!finite_n(s.zeta_rad, 3) || !positive_n(s.zeta_sigma_rad, 3) || !positive_n(s.phi_sigma_rad, 3))
      why = "zeta not finite or a 1-sigma not positive";
    else if (e->count > 0 && (s.seq <= e->last_seq || s.stamp_ns < e->last_stamp))
      why = "seq or stamp went back";
    if (why != NULL) {
      ++bad;
      printf("cyclone_monitor: sensor %u seq %llu: %s\n", s.sensor_id, (unsigned long long)s.seq, why);
    }
    e->count++;
    e->last_seq = s.seq;
    e->last_stamp = s.stamp_ns;
  }
  for (int k = 0; k < n_seen; ++k)
    printf("cyclone_monitor: sensor %u: %llu states, last seq %llu, last stamp %.3f s\n", seen[k].id, seen[k].count,
           seen[k].last_seq, (double)seen[k].last_stamp * 1e-9);
  printf("cyclone_monitor: %d sensor(s), %d failed check(s)\n", n_seen, bad);
  dds_delete(pp);
  if (n_seen == 0) return 2;
  return bad == 0 ? 0 : 3;
}
