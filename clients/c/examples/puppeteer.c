/* A puppeteer: every line of standard input is a directive for the stage ("Otto \"Wave\"",
 * "Izzy set my \"mood\" to .8"); each is answered "ok" or with the stage's reason.
 *
 *     improv-puppeteer [nats://127.0.0.1:4222] [STAGE]
 */
#include <improv/client.h>
#include <stdio.h>
#include <string.h>

int main(int argc, char **argv) {
  const char *url = argc > 1 ? argv[1] : "nats://127.0.0.1:4222";
  const char *stage = argc > 2 ? argv[2] : "improv";
  improv_client *client = NULL;
  if (improv_connect(url, stage, &client) != 0) {
    fprintf(stderr, "improv-puppeteer: %s\n", improv_error(client));
    improv_close(client);
    return 1;
  }
  char line[IMPROV_MAX_DIRECTIVE + 2];
  int failed = 0;
  while (fgets(line, sizeof line, stdin)) {
    line[strcspn(line, "\r\n")] = '\0';
    if (line[0] == '\0') continue;
    if (improv_send(client, line) == 0) {
      puts("ok");
    } else {
      printf("%s\n", improv_error(client));
      failed = 1;
    }
    fflush(stdout);
  }
  improv_close(client);
  return failed;
}
