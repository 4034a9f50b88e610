/* The paper's researcher: knowing only the names of actors and actions, make Gregor sit and
 * print what everyone on the stage does, for ten seconds (or SECONDS).
 *
 *     improv-researcher [nats://127.0.0.1:4222] [STAGE] [DIRECTIVE] [SECONDS]
 */
#include <improv/client.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

int main(int argc, char **argv) {
  const char *url = argc > 1 ? argv[1] : "nats://127.0.0.1:4222";
  const char *stage = argc > 2 ? argv[2] : "improv";
  const char *directive = argc > 3 ? argv[3] : "Gregor \"Sit\"";
  const double seconds = argc > 4 ? atof(argv[4]) : 10;
  improv_client *client = NULL;
  if (improv_connect(url, stage, &client) != 0) {
    fprintf(stderr, "improv-researcher: %s\n", improv_error(client));
    improv_close(client);
    return 1;
  }
  if (improv_send(client, directive) != 0) {
    fprintf(stderr, "improv-researcher: %s\n", improv_error(client));
  }
  char event[8192];
  const time_t end = time(NULL) + (time_t)seconds;
  while (time(NULL) < end) {
    int n = improv_receive(client, 200, event, sizeof event);
    if (n > 0) {
      puts(event); /* {"t":1.5,"actor":"Gregor","event":"action.select",...} */
    } else if (n < 0) {
      fprintf(stderr, "improv-researcher: %s\n", improv_error(client));
      if (n != IMPROV_ESLOW) break;
    }
  }
  improv_close(client);
  return 0;
}
