/* perf/triad.c — the memory bandwidth a thread team gets here, to compare the sweeps' traffic with (perf/RESULTS.md,
 * "Not flat above 1024²"): a STREAM-like triad a[i] = b[i] + 3 c[i] over three 512 MiB arrays, best of 5.
 *   gcc -O2 -fopenmp perf/triad.c -o /tmp/triad && OMP_NUM_THREADS=2 /tmp/triad */
#include <stdio.h>
#include <stdlib.h>
#include <omp.h>
int main(void) {
  const long n = 1L << 26;  /* 64 Mi doubles = 512 MiB per array */
  double *a = malloc(n * 8), *b = malloc(n * 8), *c = malloc(n * 8);
#pragma omp parallel for
  for (long i = 0; i < n; ++i) { a[i] = 1; b[i] = 2; c[i] = 3; }
  double best = 1e9;
  for (int r = 0; r < 5; ++r) {
    double t = omp_get_wtime();
#pragma omp parallel for
    for (long i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
    t = omp_get_wtime() - t;
    if (t < best) best = t;
  }
  /* triad: 2 reads + 1 write (+1 write-allocate read) */
  printf("triad %.1f GB/s (3 arrays), %.1f GB/s with write-allocate\n", 3.0 * n * 8 / best / 1e9, 4.0 * n * 8 / best / 1e9);
  return (int)a[7];
}
