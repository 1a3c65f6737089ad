#pragma once
// Vallado 2006 elsetrec fields needed by sgp4() after sgp4init(). Implementation detail of Sgp4.
namespace adcs::astro::detail {

struct Sgp4Elements {
  // gravity constants
  double tumin{0}, mus{0}, radiusearthkm{0}, xke{0}, j2{0}, j3{0}, j4{0}, j3oj2{0};
  char operationmode{'i'};
  char method{'n'};
  int isimp{0};
  // near-earth
  double aycof{0}, con41{0}, cc1{0}, cc4{0}, cc5{0}, d2{0}, d3{0}, d4{0}, delmo{0}, eta{0}, argpdot{0},
      omgcof{0}, sinmao{0}, t2cof{0}, t3cof{0}, t4cof{0}, t5cof{0}, x1mth2{0}, x7thm1{0}, mdot{0},
      nodedot{0}, xlcof{0}, xmcof{0}, nodecf{0};
  // deep space
  int irez{0};
  double d2201{0}, d2211{0}, d3210{0}, d3222{0}, d4410{0}, d4422{0}, d5220{0}, d5232{0}, d5421{0},
      d5433{0}, dedt{0}, del1{0}, del2{0}, del3{0}, didt{0}, dmdt{0}, dnodt{0}, domdt{0}, e3{0}, ee2{0},
      peo{0}, pgho{0}, pho{0}, pinco{0}, plo{0}, se2{0}, se3{0}, sgh2{0}, sgh3{0}, sgh4{0}, sh2{0},
      sh3{0}, si2{0}, si3{0}, sl2{0}, sl3{0}, sl4{0}, gsto{0}, xfact{0}, xgh2{0}, xgh3{0}, xgh4{0},
      xh2{0}, xh3{0}, xi2{0}, xi3{0}, xl2{0}, xl3{0}, xl4{0}, xlamo{0}, zmol{0}, zmos{0}, atime{0},
      xli{0}, xni{0};
  // mean elements at epoch (radians, rad/min)
  double bstar{0}, ecco{0}, argpo{0}, inclo{0}, mo{0}, no_kozai{0}, no_unkozai{0}, nodeo{0};
  double a{0}, altp{0}, alta{0};
  double epochDays1950{0};  // epoch in days since 1950 Jan 0.0 (Vallado "epoch")
  int initError{0};
};

}  // namespace adcs::astro::detail
