// SPDX-License-Identifier: MIT
/* LeakSanitizer's tracer crash of GCC 12's sanitizer runtime, without the project: threads that
 * use a dlopen'd library's thread-local block are alive when the process exits (as Mesa's and
 * osgDB's threads are), and the exit-time leak check scans a range the __tls_get_addr
 * interceptor made up. See repro.sh. Arguments: [threads] [leak]. */
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

static pthread_mutex_t m = PTHREAD_MUTEX_INITIALIZER;
static pthread_cond_t c = PTHREAD_COND_INITIALIZER;
static int started = 0;
static void (*touch)(void);
static void (*keep)(void *);

static void *worker(void *arg)
{
    (void)arg;
    touch();           /* this thread's block of libtlslib.so */
    keep(malloc(100)); /* reachable only through that block: no leak */
    pthread_mutex_lock(&m);
    ++started;
    pthread_cond_broadcast(&c);
    for (;;)
        pthread_cond_wait(&c, &m); /* still alive at exit */
    return NULL;
}

int main(int argc, char **argv)
{
    const int n = argc > 1 ? atoi(argv[1]) : 1;
    void *lib = dlopen("./libtlslib.so", RTLD_NOW);
    if (!lib)
    {
        fprintf(stderr, "%s\n", dlerror());
        return 2;
    }
    touch = (void (*)(void))dlsym(lib, "touch_block");
    keep = (void (*)(void *))dlsym(lib, "keep_in_block");
    for (int i = 0; i < n; ++i)
    {
        pthread_t t;
        pthread_create(&t, NULL, worker, NULL);
    }
    pthread_mutex_lock(&m);
    while (started < n)
        pthread_cond_wait(&c, &m);
    pthread_mutex_unlock(&m);
    if (argc > 2)
    {
        void *volatile lost = malloc(77); /* a real leak, which must still be reported */
        lost = NULL;
        (void)lost;
    }
    printf("%d thread(s) alive with a block of libtlslib.so each: exit\n", n);
    return 0; /* LeakSanitizer's exit-time check runs now */
}
