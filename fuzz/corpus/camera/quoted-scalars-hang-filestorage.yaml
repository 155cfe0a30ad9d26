%YAML:1.0
---%Yn;      :0
-'0
-''''13630102, 0.,
 %     2.2
# crashlab cam85 e3