t,x,y,psi,v,omega
0,0,0,abc,0,0
