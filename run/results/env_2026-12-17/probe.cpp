// probe: static reach grid and step responses of the hand in a scene (our or genuine)
#include <mujoco/mujoco.h>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <string>
static mjModel* m; static mjData* d; static int mocap, hand;
static void step_env(const double* mp) {
  for (int k=0;k<3;++k) d->mocap_pos[3*mocap+k]=mp[k];
  double* q=d->mocap_quat+4*mocap; q[0]=1;q[1]=0;q[2]=1;q[3]=0;
  d->ctrl[0]=-1; d->ctrl[1]=1;
  for(int s=0;s<5;++s) mj_step(m,d);
}
static void start(double* mp){ mj_resetData(m,d); mp[0]=0;mp[1]=0.6;mp[2]=0.2; for(int i=0;i<50;++i) step_env(mp);}
int main(int argc,char**argv){
  char err[1000]; m=mj_loadXML(argv[1],0,err,1000); if(!m){printf("%s\n",err);return 1;}
  d=mj_makeData(m); mocap=m->body_mocapid[mj_name2id(m,mjOBJ_BODY,"mocap")]; hand=mj_name2id(m,mjOBJ_BODY,"hand");
  std::string mode=argv[2];
  int mb=mj_name2id(m,mjOBJ_BODY,"mocap");
  for(int e=0;e<m->neq;++e) if(m->eq_type[e]==mjEQ_WELD && ((m->eq_obj1id[e]==mb&&m->eq_obj2id[e]==hand)||(m->eq_obj2id[e]==mb&&m->eq_obj1id[e]==hand))){
    double w[11]={0,0,0,0,0,0,1,0,0,0,1}; for(int k=0;k<11;++k) m->eq_data[mjNEQDATA*e+k]=w[k];}
  printf("invweight0 hand %.4f %.4f\n", m->body_invweight0[2*hand], m->body_invweight0[2*hand+1]);
  { double mp[3]; start(mp); for(int i=0;i<30;++i) step_env(mp); printf("rest: hand-mocap %.4f %.4f %.4f\n", d->xpos[3*hand]-mp[0], d->xpos[3*hand+1]-mp[1], d->xpos[3*hand+2]-mp[2]); }
  if(mode=="grid"){
    double xs[]={-0.3,0,0.3}, zs[]={0.05,0.15,0.3,0.45};
    for(double x:xs) for(double z:zs){
      double mp[3]; start(mp); double tgt[3]={x,1.0,z};
      for(int i=0;i<200;++i){ bool done=true; for(int k=0;k<3;++k){double dd=tgt[k]-mp[k]; if(fabs(dd)>1e-9)done=false; mp[k]+=fmax(-0.01,fmin(0.01,dd));} step_env(mp); if(done)break;}
      printf("grid x %.2f z %.2f :", x, z);
      for(int i=0;i<=150;++i){ if(i%25==0) printf(" [%d] %.3f %.3f %.3f", i, d->xpos[3*hand],d->xpos[3*hand+1],d->xpos[3*hand+2]); step_env(mp);}
      printf("\n");
    }
  } else if(mode=="steps"){
    double dirs[6][3]={{1,0,0},{-1,0,0},{0,1,0},{0,-1,0},{0,0,1},{0,0,-1}};
    for(auto& dv:dirs){ double mp[3]; start(mp); double h0[3]; for(int k=0;k<3;++k)h0[k]=d->xpos[3*hand+k];
      printf("dir %+.0f %+.0f %+.0f :", dv[0],dv[1],dv[2]);
      for(int i=0;i<40;++i){ if(i<12) for(int k=0;k<3;++k) mp[k]+=0.01*dv[k]; step_env(mp);
        double along=0; for(int k=0;k<3;++k) along+=(d->xpos[3*hand+k]-h0[k])*dv[k];
        if(i<20 || i%5==0) printf(" %.4f", along);}
      printf("\n");
    }
  }
}
