/*
 * wake_probe: how late does a SCHED_FIFO thread wake on this machine? The
 * platform floor under the HIL's deadline-miss figure (docs/performance.md
 * "## HIL"). 10 000 periods of 1 ms on absolute CLOCK_MONOTONIC deadlines,
 * pinned to CPU, mlockall, SCHED_FIFO 80; sleeps until SPIN_US before each
 * deadline, then spins to it; counts wake-ups more than 50/100/500 us late.
 *   cc -O2 -o /tmp/wake_probe hal/linux/tools/wake_probe.c && /tmp/wake_probe CPU SPIN_US
 * Not part of the build.
 */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <sched.h>
#include <sys/mman.h>
static long long now(){struct timespec t;clock_gettime(CLOCK_MONOTONIC,&t);return t.tv_sec*1000000000LL+t.tv_nsec;}
int main(int c,char**v){int cpu=atoi(v[1]);long long spin=atoll(v[2])*1000;cpu_set_t s;CPU_ZERO(&s);CPU_SET(cpu,&s);sched_setaffinity(0,sizeof s,&s);
struct sched_param sp={.sched_priority=80};if(sched_setscheduler(0,SCHED_FIFO,&sp))perror("fifo");mlockall(3);
int n=10000;long long t0=now()+1000000,over50=0,over100=0,over500=0,mx=0;
for(int k=0;k<n;k++){long long d=t0+k*1000000LL,w=d-spin;struct timespec ts={w/1000000000LL,w%1000000000LL};clock_nanosleep(CLOCK_MONOTONIC,TIMER_ABSTIME,&ts,0);while(now()<d);long long l=now()-d;if(l>50000)over50++;if(l>100000)over100++;if(l>500000)over500++;if(l>mx)mx=l;}
printf("cpu%d spin%lld: >50us %lld >100us %lld >500us %lld of %d, max %lld us\n",cpu,spin/1000,over50,over100,over500,n,mx/1000);}
