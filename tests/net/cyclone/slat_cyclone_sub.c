/* A small Cyclone DDS subscriber of slat's team topic, its type from the same
 * IDL (net/idl/TeamMessage.idl) through Cyclone's idlc: the interop check
 * that a DDS implementation other than Fast DDS reads what slat-net publishes.
 *
 *   slat_cyclone_sub DOMAIN PARTITION COUNT TIMEOUT_S
 *
 * Prints one line per sample: "team player sequence pose_x pose_y balls ball_range",
 * and exits 0 after COUNT samples, 1 when the time ran out first, 2 on usage errors. */
#include <stdio.h>
#include <stdlib.h>

#include "TeamMessage.h"
#include "dds/dds.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: %s DOMAIN PARTITION COUNT TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const char* partition = argv[2];
  const int count = atoi(argv[3]);
  const double timeout_s = atof(argv[4]);

  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  const dds_entity_t topic = dds_create_topic(participant, &slat_net_idl_TeamMessage_desc, "slat_team", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_partition1(qos, partition);
  const dds_entity_t subscriber = dds_create_subscriber(participant, qos, NULL);
  dds_delete_qos(qos);
  dds_qos_t* rqos = dds_create_qos();
  dds_qset_reliability(rqos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(rqos, DDS_HISTORY_KEEP_LAST, 16);
  const dds_entity_t reader = dds_create_reader(subscriber, topic, rqos, NULL);
  dds_delete_qos(rqos);
  if (topic < 0 || subscriber < 0 || reader < 0) {
    fprintf(stderr, "cannot create the topic or reader\n");
    return 1;
  }

  int received = 0;
  const dds_time_t end = dds_time() + (dds_time_t)(timeout_s * 1e9);
  while (received < count && dds_time() < end) {
    void* samples[1] = {NULL};
    dds_sample_info_t info[1];
    const int n = dds_take(reader, samples, info, 1, 1);
    if (n > 0 && info[0].valid_data) {
      const slat_net_idl_TeamMessage* m = (const slat_net_idl_TeamMessage*)samples[0];
      printf("%u %u %u %.1f %.1f %u %.1f\n", m->team, m->player, m->sequence_number, m->pose.x_mm, m->pose.y_mm,
             m->ball._length, m->ball._length > 0 ? m->ball._buffer[0].range_mm : 0.0f);
      fflush(stdout);
      ++received;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    if (n <= 0) dds_sleepfor(DDS_MSECS(5));
  }
  dds_delete(participant);
  return received >= count ? 0 : 1;
}
