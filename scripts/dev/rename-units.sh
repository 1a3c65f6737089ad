#!/usr/bin/env bash
# Unit suffixes in C++ identifiers (issue 13 item 3; convention in docs/architecture.md "Naming").
#
# Re-runnable and idempotent: every rule renames a whole identifier (\b...\b), and a renamed name
# (r_I_m) no longer matches its old one (r_I), so a second run changes nothing. Run it from anywhere
# inside the repository after merging a branch that still uses old names; then build and review
# `git diff`.
#
#   scripts/dev/rename-units.sh            rename in place, list what changed and what needs a hand
#   scripts/dev/rename-units.sh --dry-run  only list
#
# What it never changes: string and character literals (raw strings included), so TOML keys, CSV
# columns, JSON members and error texts keep their spelling (e.g. "omega_BI_B_rad_s", "r_E",
# "rate_hz"); and any file that is not C++ source (docs, TOML, CSV, JSON, Python). Comments are code
# for this script: a comment naming r_I becomes r_I_m, which is what it names after the rename.
#
# Safety on a tree with other changes: in a file that declares both the old and the new name (a
# variable, parameter or member of each), the rule is skipped for that file and reported, since two
# different things would then share one name. Rules with a scope only touch files matching the
# scope's regular expression (a path, or a word the file must contain).
set -euo pipefail

dry_run=0
case "${1:-}" in
  "") ;;
  --dry-run) dry_run=1 ;;
  -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "rename-units.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
esac

root=$(git rev-parse --show-toplevel)
cd "$root"

# Rules, one a line: OLD NEW [path=REGEX] [word=REGEX] [before=REGEX] [after=REGEX]
#   OLD, NEW   whole identifiers (matched as \bOLD\b)
#   path=      only files whose repository path matches; word= only files whose code matches
#   before=, after=   context the occurrence must have (Perl look-behind/look-ahead, not renamed;
#              look-behind is fixed-width); write a space inside a regex as \x20
#   ok=        files where both names are declared and were checked by hand to be in different scopes
rules=$(cat <<'RULES'
# --- commit 4aa4253 (the first partial application), folded in so one script covers all ---
rate_rad_s                      rate_radps
detumbleThreshold_rad_s         detumbleThreshold_radps
zeroRateOffsetBound_rad_s       zeroRateOffsetBound_radps
lsb_rad_s                       lsb_radps
omega_S                         omega_S_radps
magField_S                      magField_S_T
gyroBias_B                      gyroBias_B_radps
attitudeError_B                 attitudeError_B_rad
# --- the frame-change formulas in comments use a generic vector x, which has no unit ---
v_B                             x_B       after=\x20=\x20q_BI\x20\*\x20v_I\b
v_B                             x_B       after=\x20=\x20dcm\(q_BI\)\x20v_I\b
v_O                             x_O       after=\x20=\x20(?:dcm_OI|q_OI)\x20\*\x20v_I\b
v_I                             x_I       before=x_B\x20=\x20q_BI\x20\*\x20
v_I                             x_I       before=x_B\x20=\x20dcm\(q_BI\)\x20
v_I                             x_I       before=x_O\x20=\x20dcm_OI\x20\*\x20
v_I                             x_I       before=x_O\x20=\x20q_OI\x20\*\x20
# --- position, velocity, rate (protocol messages, plant truth, astro frames, flight) ---
r_I                             r_I_m     path=^(?!bench/)
v_I                             v_I_mps   path=^(?!bench/)
r_E                             r_E_m
v_E                             v_E_mps
rSun_I                          rSun_I_m
omega_BI_B                      omega_BI_B_radps
omega_OI_O                      omega_OI_O_radps
omega_BT_B                      omega_BT_B_radps
omega_B                         omega_B_radps  ok=^flight/core/include/adcs/flight/detumbling\.hpp$
omega0_B                        omega0_B_radps
omegaRaw_B                      omegaRaw_B_radps
bias_B                          bias_B_radps
# --- magnetic field ---
magField_I                      magField_I_T
magField_B                      magField_B_T
field_B                         field_B_T
b_B                             b_B_T
bdot_B                          bdot_B_Tps  ok=^flight/core/include/adcs/flight/detumbling\.hpp$
bdotRaw_B                       bdotRaw_B_Tps
# --- dipoles ---
dipole_B                        dipole_B_Am2
mtqDipole_B                     mtqDipole_B_Am2
residualDipoleConst_B           residualDipoleConst_B_Am2
dipoleSigma_B                   dipoleSigma_B_Am2
m_B                             m_B_Am2
# --- torques, momentum, inertia, lever arms ---
torque_B                        torque_B_Nm
extraTorque_B                   extraTorque_B_Nm
gravityGradient_B               gravityGradient_B_Nm
aerodynamic_B                   aerodynamic_B_Nm
solarPressure_B                 solarPressure_B_Nm
noise_B                         noise_B_Nm
magnetorquer_B                  magnetorquer_B_Nm
torqueGravityGradient_B         torqueGravityGradient_B_Nm
torqueAero_B                    torqueAero_B_Nm
torqueSrp_B                     torqueSrp_B_Nm
torqueResidual_B                torqueResidual_B_Nm
torqueMagnetorquer_B            torqueMagnetorquer_B_Nm
angularMomentum_I               angularMomentum_I_Nms
inertia_B                       inertia_B_kgm2
centreFromCom_B                 centreFromCom_B_m
geometricCentreFromCom_B        geometricCentreFromCom_B_m
# residualDipole_B is two things: a torque in plant::DisturbanceTorques and a dipole in plant::Truth.
residualDipole_B residualDipole_B_Nm before=torques\.
residualDipole_B residualDipole_B_Nm before=\bt\. path=^plant/src/plant\.cpp$
residualDipole_B residualDipole_B_Nm before=solarPressure_B_Nm\x20\+\x20 path=^plant/include/adcs/plant/plant\.hpp$
residualDipole_B residualDipole_B_Nm after=\x20=\x20Eigen::Vector3d::Zero\(\);\s*//\x20JNANAM\x20eq\.\x2061-63 path=^plant/include/adcs/plant/plant\.hpp$
residualDipole_B residualDipole_B_Am2 before=truth\.
residualDipole_B residualDipole_B_Am2 before=^\x20\x20Eigen::Vector3d\x20 after=\x20=\x20Eigen::Vector3d::Zero\(\);$ path=^plant/include/adcs/plant/plant\.hpp$
# --- astro::Geodetic / Geocentric members (member accesses and the declarations) ---
latitude latitude_rad before=\. word=\b(Geodetic|Geocentric|geodeticFromEcef|geocentricFromEcef)\b
latitude latitude_rad before=-> word=\b(Geodetic|Geocentric|geodeticFromEcef|geocentricFromEcef)\b
longitude longitude_rad before=\. word=\b(Geodetic|Geocentric|geodeticFromEcef|geocentricFromEcef)\b
longitude longitude_rad before=-> word=\b(Geodetic|Geocentric|geodeticFromEcef|geocentricFromEcef)\b
height height_m before=\. word=\b(Geodetic|Geocentric|geodeticFromEcef|geocentricFromEcef)\b
height height_m before=-> word=\b(Geodetic|Geocentric|geodeticFromEcef|geocentricFromEcef)\b
radius radius_m before=\. word=\b(Geodetic|Geocentric|geodeticFromEcef|geocentricFromEcef)\b
radius radius_m before=-> word=\b(Geodetic|Geocentric|geodeticFromEcef|geocentricFromEcef)\b
latitude latitude_rad before=^\x20\x20double\x20 after=\{0\.0\}; path=^astro/include/adcs/astro/frames\.hpp$ ok=^astro/include/adcs/astro/frames\.hpp$
longitude longitude_rad before=^\x20\x20double\x20 after=\{0\.0\}; path=^astro/include/adcs/astro/frames\.hpp$ ok=^astro/include/adcs/astro/frames\.hpp$
height height_m before=^\x20\x20double\x20 after=\{0\.0\}; path=^astro/include/adcs/astro/frames\.hpp$
radius radius_m before=^\x20\x20double\x20 after=\{0\.0\}; path=^astro/include/adcs/astro/frames\.hpp$
# --- compound and lower-case suffixes ("never _rad_s"; Hz with a capital) ---
velocitySigma_m_s               velocitySigma_mps
speedOfLight_m_s                speedOfLight_mps
offsetTempDriftBound_rad_s_K    offsetTempDriftBound_radpsPerK
arwDensity_rad_s_sqrtHz         arwDensity_radpsPerRtHz
biasRandomWalk_rad_s2_sqrtHz    biasRandomWalk_radps2PerRtHz
rate_hz                         rate_Hz
truthRate_hz                    truthRate_Hz
v_km_s                          v_kmps
v_I_km_s                        v_I_kmps  ok=^bench/include/adcs/bench/metrics\.hpp$
resistance_ohm                  resistance_Ohm
# --- adcs-model's arguments (non-SI, as the command line takes them) ---
latDeg                          lat_deg
lonDeg                          lon_deg
radiusKm                        radius_km
altKm                           alt_km
rKm                             r_km
RULES
)

# Identifiers that no rule can rename blindly; listed after the run when any are left.
review='\bresidualDipole_B\b'

files=$(git ls-files -- '*.cpp' '*.hpp' '*.h' '*.cc' | grep -E '^(protocol|plant|flight|astro|daemon|bench|paths|tests)/' || true)

RULES="$rules" REVIEW="$review" DRY_RUN="$dry_run" perl -e '
use strict; use warnings;
my @rules;
for my $line (split /\n/, $ENV{RULES}) {
  next if $line =~ /^\s*(#|$)/;
  my ($old, $new, @opts) = split /\s+/, $line;
  die "bad rule: $line\n" unless defined $new && $old =~ /^\w+$/ && $new =~ /^\w+$/;
  my %r = (bare => $old, new => $new, path => "", word => "", before => "", after => "", ok => "");
  for (@opts) { my ($k, $v) = /^(path|word|before|after|ok)=(.+)$/ or die "bad option $_ in: $line\n"; $r{$k} = $v; }
  $r{pat} = ($r{before} ne "" ? "(?<=$r{before})" : "") . "\\b$old\\b" . ($r{after} ne "" ? "(?=$r{after})" : "");
  push @rules, \%r;
}
my $decl = qr/(?:Vector3d|Vec3|Matrix3d|Mat3|double|float|auto|std::array<double, 3>|std::vector<double>)\s*[&*]?\s*(?:const\s+)?/;
my ($changed, %count, @skipped, @review) = (0);
for my $file (@ARGV) {
  open my $fh, "<", $file or die "$file: $!"; local $/; my $text = <$fh>; close $fh;
  # Split into code and literals: raw strings, strings, char literals (line-bounded).
  my @parts = split /(R"([^()\\\s"]{0,16})\(.*?\)\2"|"(?:\\.|[^"\\\n])*"|\x27(?:\\.|[^\x27\\\n])\x27)/s, $text;
  # split returns code, literal, raw-string delimiter (or undef), code, ...: keep [is-literal, text]
  my @seg; for (my $i = 0; $i < @parts; $i += 3) {
    push @seg, [0, $parts[$i]];
    push @seg, [1, $parts[$i + 1]] if defined $parts[$i + 1];
  }
  my $code = join "", map { $_->[0] ? "" : $_->[1] } @seg;
  my $orig = $text;
  for my $r (@rules) {
    next if $r->{path} ne "" && $file !~ /$r->{path}/;
    next if $r->{word} ne "" && $code !~ /$r->{word}/;
    my $old = qr/$r->{pat}/m;
    next unless $code =~ $old;
    my ($ob, $n) = ($r->{bare}, $r->{new});
    if ($code =~ /$decl\b$ob\b/ && $code =~ /$decl\b$n\b/ && !($r->{ok} ne "" && $file =~ /$r->{ok}/)) {
      push @skipped, "$file: declares both $ob and $n; rule $ob -> $n not applied";
      next;
    }
    for my $s (@seg) {
      next if $s->[0];
      my $k = ($s->[1] =~ s/$old/$n/g);
      $count{"$ob -> $n"} += $k if $k;
    }
    $code = join "", map { $_->[0] ? "" : $_->[1] } @seg;
  }
  $text = join "", map { $_->[1] } @seg;
  if ($text ne $orig) {
    $changed++;
    print "changed: $file\n";
    unless ($ENV{DRY_RUN}) { open my $out, ">", $file or die "$file: $!"; print $out $text; close $out; }
  }
  push @review, $file if $code =~ /$ENV{REVIEW}/;
}
printf "%6d  %s\n", $count{$_}, $_ for sort keys %count;
print "$changed file(s) ", ($ENV{DRY_RUN} ? "would change" : "changed"), "\n";
print "SKIPPED $_\n" for @skipped;
print "REVIEW by hand (a name no rule renames blindly is left): $_\n" for @review;
' $files
